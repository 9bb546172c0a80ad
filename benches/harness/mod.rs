//! The benches' harness: the shape of criterion's API (`benchmark_group`, `bench_function`,
//! `iter`) on `pfaff::bench::ns_per_call` (the median over batches of calibrated size), so the
//! benches need no benchmarking crate in the test build's dependency tree. `cargo bench` prints
//! one line per benchmark, `group/name: X ns/iter`; `cargo bench -- FILTER` runs the benchmarks
//! whose `group/name` contains FILTER. The speed goals themselves are ratios measured in one run
//! by `cargo run --release --example bench_report` (docs/benchmarks.md).

use std::hint::black_box;

/// The benchmark runner of one bench binary.
pub struct Criterion {
    filter: Option<String>,
}

impl Criterion {
    /// From the command line: the first argument that is not a flag is the filter.
    pub fn from_args() -> Self {
        Self {
            filter: std::env::args().skip(1).find(|a| !a.starts_with('-')),
        }
    }

    /// A group of benchmarks, named in the output.
    pub fn benchmark_group(&mut self, name: &str) -> Group<'_> {
        Group {
            c: self,
            name: name.to_owned(),
            batches: 15,
        }
    }
}

/// A named group of benchmarks.
pub struct Group<'a> {
    c: &'a Criterion,
    name: String,
    batches: usize,
}

impl Group<'_> {
    /// The number of timed batches per benchmark (default 15).
    pub fn sample_size(&mut self, n: usize) {
        self.batches = n.max(3);
    }

    /// Runs one benchmark (unless filtered out) and prints its time per iteration.
    pub fn bench_function(&mut self, id: &str, f: impl FnOnce(&mut Bencher)) {
        let full = format!("{}/{id}", self.name);
        if self
            .c
            .filter
            .as_ref()
            .is_some_and(|p| !full.contains(p.as_str()))
        {
            return;
        }
        let mut b = Bencher {
            batches: self.batches,
            ns: f64::NAN,
        };
        f(&mut b);
        println!("{full:<60} {:>12.1} ns/iter", b.ns);
    }

    /// Ends the group.
    pub fn finish(self) {}
}

/// Times the routine of one benchmark.
pub struct Bencher {
    batches: usize,
    ns: f64,
}

impl Bencher {
    /// Times `routine` (its result goes through `black_box`).
    pub fn iter<R>(&mut self, mut routine: impl FnMut() -> R) {
        self.ns = pfaff::bench::ns_per_call(
            || {
                black_box(routine());
            },
            self.batches,
            20.0,
        );
    }
}
