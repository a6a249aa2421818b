//! The one place where the engine runs work in parallel (rayon), deterministically.
//!
//! Every parallel loop writes only to its own output element (a pair's force, a particle's
//! total), and every sum over pairs is taken per particle in a fixed order, so the result
//! is the same bits whatever the number of threads.

use rayon::prelude::*;

use crate::error::EngineError;

/// Below this many items a loop runs serially (rayon's overhead dominates).
const SERIAL_BELOW: usize = 512;

/// A thread pool of a fixed size.
#[derive(Debug)]
pub struct Exec {
    pool: Option<std::sync::Arc<rayon::ThreadPool>>,
    threads: usize,
}

/// Most worker threads a simulation may ask for: more than any machine caking runs on has
/// cores, and a bound on what a mistyped count makes the pool start.
pub const MAX_THREADS: usize = 1024;

impl Exec {
    /// A pool of `threads` threads (1 = serial, no pool), 1 ..= [`MAX_THREADS`].
    pub fn new(threads: usize) -> Result<Self, EngineError> {
        if threads == 0 || threads > MAX_THREADS {
            return Err(EngineError::InvalidParameter {
                name: "simulation.threads".into(),
                value: threads as f64,
                requirement: "a whole number from 1 to 1024 (exec::MAX_THREADS)",
            });
        }
        let pool = if threads > 1 {
            Some(std::sync::Arc::new(
                rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .map_err(|e| EngineError::InvalidSetup(format!("thread pool: {e}")))?,
            ))
        } else {
            None
        };
        Ok(Exec { pool, threads })
    }

    /// Runs `f` on one of the pool's threads (here, without a pool), so that the parallel
    /// loops it starts hand work to the other threads from inside the pool: the calling
    /// thread does its own block instead of sleeping until the pool wakes it.
    pub fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        match &self.pool {
            Some(pool) => std::sync::Arc::clone(pool).install(f),
            None => f(),
        }
    }

    /// A handle that runs work in this pool ([`Exec::install`]) while the `Exec` itself is
    /// borrowed by that work.
    pub fn handle(&self) -> Exec {
        Exec {
            pool: self.pool.clone(),
            threads: self.threads,
        }
    }

    /// Number of threads.
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Calls `f(index, &mut item)` for every item of `items`, in parallel when worthwhile:
    /// thread t of T takes the fixed block t n / T .. (t + 1) n / T ([`Exec::blocks`]), so
    /// that a thread works on the same items in every loop of a step (with work stealing a
    /// block goes to whichever thread is free, and its cache lines move between cores).
    #[inline]
    pub fn for_each_mut<T: Send, F: Fn(usize, &mut T) + Sync + Send>(&self, items: &mut [T], f: F) {
        // Zipped with a slice of `()`, which takes no memory and compiles away.
        let mut none = vec![(); items.len()];
        self.for_each_mut2(
            items,
            &mut none,
            #[inline(always)]
            |i, x, _| f(i, x),
        );
    }

    /// As [`Exec::for_each_mut`] over two slices of equal length zipped. Written out rather
    /// than as [`Exec::for_each_mut3`] with a slice of `()`: that triple zip cost the
    /// contact pass and the gather about 10 % more instructions (callgrind).
    #[inline]
    pub fn for_each_mut2<A: Send, B: Send, F: Fn(usize, &mut A, &mut B) + Sync + Send>(
        &self,
        a: &mut [A],
        b: &mut [B],
        f: F,
    ) {
        debug_assert_eq!(a.len(), b.len());
        match &self.pool {
            Some(pool) if a.len() >= SERIAL_BELOW => {
                let blocks = self.blocks(a.len());
                let mut parts = Vec::with_capacity(self.threads);
                let (mut rest_a, mut rest_b) = (a, b);
                for w in blocks.windows(2) {
                    let (head_a, tail_a) = rest_a.split_at_mut(w[1] - w[0]);
                    let (head_b, tail_b) = rest_b.split_at_mut(w[1] - w[0]);
                    parts.push(std::sync::Mutex::new((w[0], head_a, head_b)));
                    (rest_a, rest_b) = (tail_a, tail_b);
                }
                pool.broadcast(|ctx| {
                    let mut part = parts[ctx.index()].lock().unwrap_or_else(|e| e.into_inner());
                    let (first, block_a, block_b) = &mut *part;
                    block_a
                        .iter_mut()
                        .zip(block_b.iter_mut())
                        .enumerate()
                        .for_each(|(k, (x, y))| f(*first + k, x, y));
                });
            }
            _ => a
                .iter_mut()
                .zip(b.iter_mut())
                .enumerate()
                .for_each(|(i, (x, y))| f(i, x, y)),
        }
    }

    /// As [`Exec::for_each_mut`] over three slices of equal length zipped.
    #[inline]
    pub fn for_each_mut3<A: Send, B: Send, C: Send, F: Fn(usize, &mut A, &mut B, &mut C) + Sync + Send>(
        &self,
        a: &mut [A],
        b: &mut [B],
        c: &mut [C],
        f: F,
    ) {
        debug_assert!(a.len() == b.len() && a.len() == c.len());
        match &self.pool {
            Some(pool) if a.len() >= SERIAL_BELOW => {
                let blocks = self.blocks(a.len());
                let mut parts = Vec::with_capacity(self.threads);
                let (mut rest_a, mut rest_b, mut rest_c) = (a, b, c);
                for w in blocks.windows(2) {
                    let (head_a, tail_a) = rest_a.split_at_mut(w[1] - w[0]);
                    let (head_b, tail_b) = rest_b.split_at_mut(w[1] - w[0]);
                    let (head_c, tail_c) = rest_c.split_at_mut(w[1] - w[0]);
                    parts.push(std::sync::Mutex::new((w[0], head_a, head_b, head_c)));
                    (rest_a, rest_b, rest_c) = (tail_a, tail_b, tail_c);
                }
                pool.broadcast(|ctx| {
                    let mut part = parts[ctx.index()].lock().unwrap_or_else(|e| e.into_inner());
                    let (first, block_a, block_b, block_c) = &mut *part;
                    block_a
                        .iter_mut()
                        .zip(block_b.iter_mut())
                        .zip(block_c.iter_mut())
                        .enumerate()
                        .for_each(|(k, ((x, y), z))| f(*first + k, x, y, z));
                });
            }
            _ => a
                .iter_mut()
                .zip(b.iter_mut())
                .zip(c.iter_mut())
                .enumerate()
                .for_each(|(i, ((x, y), z))| f(i, x, y, z)),
        }
    }

    /// Calls `f(k0, first, m0, second)` on blocks of two families of slices (each a slice
    /// or a tuple of slices of equal length, [`Blocks`]): `first` of length n (items 0..n,
    /// blocks as [`Exec::for_each_mut2`]'s), and `second`, whose items belong to the first
    /// family's in order: the block of items k0..k1 gets the second family's
    /// `first_of(k0)..first_of(k1)` (`first_of` non-decreasing, `first_of(0) = 0`,
    /// `first_of(n)` its length). The pass over the candidate pairs uses it to write each
    /// pair's outputs and each of its bridges' in one loop. Serial: one block,
    /// `f(0, first, 0, second)`. `f` is `Copy` (a closure of shared references and
    /// values), so that each thread calls its own copy.
    #[inline]
    pub fn for_each_block_with<P, Q, G, F>(&self, first: P, second: Q, first_of: G, f: F)
    where
        P: Blocks,
        Q: Blocks,
        G: Fn(usize) -> usize,
        F: Fn(usize, P, usize, Q) + Sync + Send + Copy,
    {
        match &self.pool {
            Some(pool) if first.len() >= SERIAL_BELOW => {
                let blocks = self.blocks(first.len());
                let mut parts = Vec::with_capacity(self.threads);
                let (mut rest_p, mut rest_q) = (first, second);
                let mut m0 = 0;
                for w in blocks.windows(2) {
                    let m1 = if w[1] == blocks[self.threads] {
                        m0 + rest_q.len()
                    } else {
                        first_of(w[1]).clamp(m0, m0 + rest_q.len())
                    };
                    let (head_p, tail_p) = rest_p.split_at(w[1] - w[0]);
                    let (head_q, tail_q) = rest_q.split_at(m1 - m0);
                    parts.push(std::sync::Mutex::new(Some((w[0], head_p, m0, head_q))));
                    (rest_p, rest_q) = (tail_p, tail_q);
                    m0 = m1;
                }
                pool.broadcast(|ctx| {
                    // A copy of `f` on this thread's stack: called through the shared
                    // reference, one thread ran a whole pass in 1.72-2.20 s inside the pool
                    // against 1.13 s outside it, with the copy in 1.33 s (presumably the
                    // captured slices and constants were reloaded after each store to the
                    // outputs, which they might have aliased).
                    let own = f;
                    let part = parts[ctx.index()]
                        .lock()
                        .unwrap_or_else(|e| e.into_inner())
                        .take();
                    if let Some((k0, block_p, m0, block_q)) = part {
                        own(k0, block_p, m0, block_q);
                    }
                });
            }
            _ => f(0, first, 0, second),
        }
    }

    /// The bounds of the fixed blocks of 0..n, one per thread: `threads + 1` offsets.
    fn blocks(&self, n: usize) -> Vec<usize> {
        (0..=self.threads).map(|t| t * n / self.threads).collect()
    }

    /// Whether `f(i)` holds for some i in 0..n (the answer does not depend on the order).
    #[inline]
    pub fn any<F: Fn(usize) -> bool + Sync + Send>(&self, n: usize, f: F) -> bool {
        match &self.pool {
            Some(pool) if n >= SERIAL_BELOW => {
                pool.install(|| (0..n).into_par_iter().with_min_len(1024).any(f))
            }
            _ => (0..n).any(f),
        }
    }

    /// `(0..n).map(f).collect()`, in parallel when worthwhile (order kept).
    #[inline]
    pub fn map<T: Send, F: Fn(usize) -> T + Sync + Send>(&self, n: usize, f: F) -> Vec<T> {
        match &self.pool {
            Some(pool) if n >= SERIAL_BELOW => pool.install(|| (0..n).into_par_iter().map(f).collect()),
            _ => (0..n).map(f).collect(),
        }
    }

    /// Splits 0..n into contiguous chunks (one when serial, a few per thread otherwise),
    /// clears `buffers` to one buffer per chunk (reusing their storage) and calls
    /// `f(chunk, &mut buffer)` for each, in parallel when worthwhile. Concatenating the
    /// buffers in order gives the same result whatever the number of threads, as long as
    /// `f` appends to its buffer in index order.
    pub fn fill_chunks<T: Send, F: Fn(std::ops::Range<usize>, &mut Vec<T>) + Sync + Send>(
        &self,
        n: usize,
        buffers: &mut Vec<Vec<T>>,
        f: F,
    ) {
        let chunks = match &self.pool {
            Some(_) if n >= SERIAL_BELOW => (4 * self.threads).min(n.div_ceil(256)),
            _ => 1,
        };
        buffers.resize_with(chunks, Vec::new);
        buffers.truncate(chunks);
        let size = n.div_ceil(chunks.max(1));
        let run = |c: usize, buf: &mut Vec<T>| {
            buf.clear();
            f((c * size).min(n)..((c + 1) * size).min(n), buf);
        };
        match &self.pool {
            Some(pool) if chunks > 1 => pool.install(|| {
                buffers
                    .par_iter_mut()
                    .enumerate()
                    .for_each(|(c, buf)| run(c, buf))
            }),
            _ => buffers.iter_mut().enumerate().for_each(|(c, buf)| run(c, buf)),
        }
    }
}

/// A family of mutable slices of equal length that splits into blocks together: a slice,
/// or a pair or triple of families ([`Exec::for_each_block_with`]).
pub trait Blocks: Sized + Send {
    /// The common length.
    fn len(&self) -> usize;
    /// Whether the family is empty.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The items 0..mid and mid.. of every member.
    fn split_at(self, mid: usize) -> (Self, Self);
}

impl<T: Send> Blocks for &mut [T] {
    #[inline]
    fn len(&self) -> usize {
        <[T]>::len(self)
    }
    #[inline]
    fn split_at(self, mid: usize) -> (Self, Self) {
        self.split_at_mut(mid)
    }
}

impl<A: Blocks, B: Blocks> Blocks for (A, B) {
    #[inline]
    fn len(&self) -> usize {
        debug_assert_eq!(self.0.len(), self.1.len());
        self.0.len()
    }
    #[inline]
    fn split_at(self, mid: usize) -> (Self, Self) {
        let (a0, a1) = self.0.split_at(mid);
        let (b0, b1) = self.1.split_at(mid);
        ((a0, b0), (a1, b1))
    }
}

impl<A: Blocks, B: Blocks, C: Blocks> Blocks for (A, B, C) {
    #[inline]
    fn len(&self) -> usize {
        debug_assert!(self.0.len() == self.1.len() && self.0.len() == self.2.len());
        self.0.len()
    }
    #[inline]
    fn split_at(self, mid: usize) -> (Self, Self) {
        let (a0, a1) = self.0.split_at(mid);
        let (b0, b1) = self.1.split_at(mid);
        let (c0, c1) = self.2.split_at(mid);
        ((a0, b0, c0), (a1, b1, c1))
    }
}
