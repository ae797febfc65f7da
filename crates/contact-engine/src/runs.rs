//! A set of seeded motions run in parallel: motion `k` draws from ChaCha8
//! stream `k` of the seed, so the same seed gives the same motions on any
//! thread count, and a failure is reported as the first failing motion's.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// The failure of a set of runs: the first failing run by index.
#[derive(Debug)]
pub struct FirstFailure<E> {
    /// Its index.
    pub index: usize,
    /// How many of the set failed.
    pub failed: usize,
    /// Its error.
    pub error: E,
}

/// Run `count` runs of `run`, run `k` on ChaCha8 stream `k` of `seed`, in
/// parallel: every result in index order, or the [`FirstFailure`].
pub fn run_seeded<T, E, F>(count: usize, seed: u64, run: F) -> Result<Vec<T>, FirstFailure<E>>
where
    T: Send,
    E: Send,
    F: Fn(usize, &mut ChaCha8Rng) -> Result<T, E> + Sync,
{
    let runs: Vec<Result<T, E>> = (0..count)
        .into_par_iter()
        .map(|k| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(k as u64);
            run(k, &mut rng)
        })
        .collect();
    let failed = runs.iter().filter(|r| r.is_err()).count();
    let mut out = Vec::with_capacity(count);
    for (index, r) in runs.into_iter().enumerate() {
        match r {
            Ok(t) => out.push(t),
            Err(error) => {
                return Err(FirstFailure {
                    index,
                    failed,
                    error,
                });
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn the_same_seed_gives_the_same_runs_on_any_thread_count() {
        let draw = |_: usize, rng: &mut ChaCha8Rng| Ok::<u64, ()>(rng.next_u64());
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let a = one.install(|| run_seeded(8, 3, draw)).unwrap();
        let b = run_seeded(8, 3, draw).unwrap();
        assert_eq!(a, b);
        assert_ne!(a[0], a[1], "each run its own stream");
    }

    #[test]
    fn a_failure_is_the_first_by_index_with_the_count() {
        let r = run_seeded(6, 1, |k, _| if k % 2 == 1 { Err(k) } else { Ok(k) });
        let f = r.unwrap_err();
        assert_eq!((f.index, f.failed, f.error), (1, 3, 1));
    }
}
