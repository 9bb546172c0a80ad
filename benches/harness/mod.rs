//! The benches' harness: the shape of criterion's API (`benchmark_group`, `bench_function`,
//! `iter`) on `pfaff::bench::ns_per_call` (the median over batches of calibrated size), so the
//! benches need no benchmarking crate in the test build's dependency tree. `cargo bench` prints
//! one line per benchmark, `group/name: X ns/iter`; `cargo bench -- FILTER` runs the benchmarks
//! whose `group/name` contains FILTER. The speed goals themselves are ratios measured in one run
//! by `cargo run --release --example bench_report` (docs/benchmarks.md).

use std::hint::black_box;

/// The benchmark runner of one bench binary.
pub(crate) struct Criterion {
    filter: Option<String>,
}

impl Criterion {
    /// From the command line: the first argument that is not a flag is the filter.
    pub(crate) fn from_args() -> Self {
        Self {
            filter: std::env::args().skip(1).find(|a| !a.starts_with('-')),
        }
    }

    /// A group of benchmarks, named in the output.
    pub(crate) fn benchmark_group(&mut self, name: &str) -> Group<'_> {
        Group {
            c: self,
            name: name.to_owned(),
            batches: 15,
        }
    }
}

/// A named group of benchmarks.
pub(crate) struct Group<'a> {
    c: &'a Criterion,
    name: String,
    batches: usize,
}

impl Group<'_> {
    /// Runs one benchmark (unless filtered out) and prints its time per iteration.
    pub(crate) fn bench_function(&mut self, id: &str, f: impl FnOnce(&mut Bencher)) {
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
    pub(crate) fn finish(self) {}
}

/// Times the routine of one benchmark.
pub(crate) struct Bencher {
    batches: usize,
    ns: f64,
}

impl Bencher {
    /// Times `routine` (its result goes through `black_box`).
    pub(crate) fn iter<R>(&mut self, mut routine: impl FnMut() -> R) {
        self.ns = pfaff::bench::ns_per_call(
            || {
                black_box(routine());
            },
            self.batches,
            20.0,
        );
    }
}
