//! Time to mesh the channel (default geometry, obstacle_size = size / 4) and the disk at
//! sizes from about 2 k to 200 k triangles (more with MESH_BENCH_MAX=…): median of
//! MESH_BENCH_REPEATS (default 3) runs, written to `benches/results/meshing.csv` and a
//! log-log plot `meshing.png`.

use std::path::Path;
use std::time::Instant;

use plotters::prelude::*;
use plotters::style::FontStyle;
use sablier_mesh::{Channel, Disk, GenerateError, Mesh};

struct Row {
    kind: &'static str,
    size: f64,
    triangles: usize,
    nodes: usize,
    seconds: f64,
}

fn env_number(name: &str, default: f64) -> f64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn median_time(repeats: usize, build: &dyn Fn() -> Result<Mesh, GenerateError>) -> (Mesh, f64) {
    let mut times = Vec::new();
    let mut mesh = None;
    for _ in 0..repeats {
        let start = Instant::now();
        let built = build().expect("the benchmark meshes build");
        times.push(start.elapsed().as_secs_f64());
        mesh = Some(built);
    }
    times.sort_by(f64::total_cmp);
    (mesh.unwrap(), times[times.len() / 2])
}

fn main() {
    let repeats = env_number("MESH_BENCH_REPEATS", 3.0) as usize;
    let largest = env_number("MESH_BENCH_MAX", 2.5e5);
    let mut rows = Vec::new();
    // Triangles scale as 1/size²; the default channel (size 0.02) has about 5.8 k.
    let mut target = 2e3;
    while target <= largest {
        let size = 0.02 * (5.8e3 / target).sqrt();
        let channel = Channel {
            size,
            obstacle_size: size / 4.0,
            ..Channel::default()
        };
        let (mesh, seconds) = median_time(repeats, &|| channel.mesh());
        rows.push(Row {
            kind: "channel",
            size,
            triangles: mesh.triangles().len(),
            nodes: mesh.nodes().len(),
            seconds,
        });
        let disk = Disk {
            size: (std::f64::consts::PI / (0.25 * 3f64.sqrt() * 1.1 * target)).sqrt(),
            ..Disk::default()
        };
        let (mesh, seconds) = median_time(repeats, &|| disk.mesh());
        rows.push(Row {
            kind: "disk",
            size: disk.size,
            triangles: mesh.triangles().len(),
            nodes: mesh.nodes().len(),
            seconds,
        });
        target *= 10f64.sqrt();
    }
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/results");
    std::fs::create_dir_all(&dir).expect("benches/results can be created");
    let mut csv = String::from("kind,size,triangles,nodes,seconds,us_per_triangle\n");
    for r in &rows {
        let per = 1e6 * r.seconds / r.triangles as f64;
        csv += &format!(
            "{},{:.6e},{},{},{:.6},{:.4}\n",
            r.kind, r.size, r.triangles, r.nodes, r.seconds, per
        );
        println!(
            "{:8} size {:.3e}: {:8} triangles {:8} nodes {:9.4} s  {:.3} us/triangle",
            r.kind, r.size, r.triangles, r.nodes, r.seconds, per
        );
    }
    std::fs::write(dir.join("meshing.csv"), csv).expect("meshing.csv is written");
    plot(&rows, &dir.join("meshing.png")).expect("meshing.png is drawn");
}

fn plot(rows: &[Row], path: &Path) -> Result<(), Box<dyn std::error::Error>> {
    for (style, bytes) in [
        (FontStyle::Normal, dejavu::sans::regular()),
        (FontStyle::Bold, dejavu::sans::bold()),
    ] {
        plotters::style::register_font("sans-serif", style, bytes)
            .map_err(|_| "DejaVu Sans loads")?;
    }
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let (n_max, t_max) = rows.iter().fold((1.0f64, 1e-3f64), |(n, t), r| {
        (n.max(r.triangles as f64), t.max(r.seconds))
    });
    let t_min = rows.iter().map(|r| r.seconds).fold(f64::INFINITY, f64::min);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "sablier-mesh: time to mesh (spade CDT + refinement, 30°)",
            ("sans-serif", 22),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(
            (1e3..n_max * 1.5).log_scale(),
            (t_min * 0.5..t_max * 2.0).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("triangles")
        .y_desc("seconds (median)")
        .label_style(("sans-serif", 16))
        .draw()?;
    for (kind, colour) in [("channel", BLUE), ("disk", RED)] {
        let points: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.kind == kind)
            .map(|r| (r.triangles as f64, r.seconds))
            .collect();
        chart
            .draw_series(LineSeries::new(points.clone(), colour.stroke_width(2)))?
            .label(kind)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], colour));
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .label_font(("sans-serif", 16))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    root.present()?;
    Ok(())
}
