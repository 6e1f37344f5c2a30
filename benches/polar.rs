//! Polar parsing (one fixture of each kind) and `PolarSet::sample` (PCHIP in α, linear in Re).
use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use flightmech::input::polar::{parse_polar, read_polar_file};
use flightmech::model::polar::{OutOfRange, PolarSet};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn parse(c: &mut Criterion) {
    let files = [
        ("xfoil_pacc_9cols", "aircraft/polars/naca2412_re3.5e6.txt"),
        (
            "xflr5_foil_12values",
            "tests/fixtures/polars/03_xflr5-v6.61_foil_T1_txt_CRLF_E214.txt",
        ),
        (
            "xflr5_plane_13cols",
            "tests/fixtures/polars/04_xflr5-v6.61_plane_T1_VLM1_txt_CRLF_E214.txt",
        ),
        (
            "spreadsheet_tabs",
            "tests/fixtures/polars/p07_spreadsheet-mangled_plane_tabs.txt",
        ),
        (
            "airfoiltools_csv",
            "tests/fixtures/polars/p_airfoiltools.csv",
        ),
    ];
    let mut g = c.benchmark_group("parse_polar");
    for (name, f) in files {
        let path = root().join(f);
        let bytes = std::fs::read(&path).unwrap();
        g.bench_function(name, |b| {
            b.iter(|| parse_polar(black_box(&bytes), &path).unwrap())
        });
    }
    g.finish();
}

fn sample(c: &mut Criterion) {
    let set = PolarSet::new(
        [
            "naca2412_re2.0e6.txt",
            "naca2412_re3.5e6.txt",
            "naca2412_re5.0e6.txt",
        ]
        .iter()
        .map(|f| read_polar_file(&root().join("aircraft/polars").join(f)).unwrap())
        .collect(),
    )
    .unwrap();
    let one = PolarSet::new(vec![set.polars[1].clone()]).unwrap();
    let mut a = -0.15f64;
    c.bench_function("sample_one_polar", |b| {
        b.iter(|| {
            a = if a > 0.3 { -0.15 } else { a + 0.001 };
            one.sample(black_box(a), None, OutOfRange::Error).unwrap()
        })
    });
    c.bench_function("sample_three_polars_re", |b| {
        b.iter(|| {
            a = if a > 0.3 { -0.15 } else { a + 0.001 };
            set.sample(black_box(a), Some(black_box(2.7e6)), OutOfRange::Error)
                .unwrap()
        })
    });
}

/// A synthetic XFOIL `PACC` polar of `rows` points between −10° and +10° (thin-aerofoil lift,
/// a parabolic drag): parse time and the linear-range fit must grow linearly with the rows.
fn synthetic_polar(rows: usize) -> Vec<u8> {
    use std::fmt::Write as _;
    let mut s = String::from(
        " Calculated polar for: SYNTH\n Mach =   0.000     Re =     1.000 e 6     Ncrit =   9.000\n\n   \
         alpha    CL        CD       CDp       CM     Top_Xtr  Bot_Xtr\n  ------ -------- --------- \
         --------- -------- -------- --------\n",
    );
    for i in 0..rows {
        let a = -10.0 + 20.0 * i as f64 / (rows - 1) as f64;
        let cl = 2.0 * std::f64::consts::PI * a.to_radians();
        let _ = writeln!(
            s,
            " {a:9.6} {cl:8.5} {:9.6} {:9.6} {:8.4} 0.5000 0.5000",
            0.006 + 0.01 * cl * cl,
            0.003,
            -0.05
        );
    }
    s.into_bytes()
}

fn large(c: &mut Criterion) {
    let mut g = c.benchmark_group("parse_large_polar");
    g.sample_size(10);
    for rows in [100_000usize, 1_000_000] {
        let bytes = synthetic_polar(rows);
        let path = Path::new("synthetic.txt");
        g.bench_function(format!("{rows}_rows_parse_and_fit"), |b| {
            b.iter(|| {
                let p = parse_polar(black_box(&bytes), path).unwrap();
                p.linear_fit().slope_per_rad
            })
        });
    }
    g.finish();
}

criterion_group!(benches, parse, sample, large);
criterion_main!(benches);
