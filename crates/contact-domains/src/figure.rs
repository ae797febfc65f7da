//! Data for the paper's Figure 3 (filled in next).
