//! Extracts the laser stripe of every column of one image.
//!
//! ```text
//! cargo run --release --example extract_profile -- --image FILE --method cog --threshold 120 [--aoi x0,y0,w,h] [--csv out.csv] [--json]
//! ```

use std::process::ExitCode;

use weldscan::profile::{
    Aoi, Background, ColumnResult, ImageView, Method, PeakPolicy, ProfileExtractor, ProfileParams,
};

mod cli;

const HELP: &str = "\
extract_profile: sub-pixel laser-stripe centre per image column

USAGE:
    extract_profile --image FILE [--method M] [--threshold T] [--aoi x0,y0,w,h]
                    [--min-width N] [--max-width N] [--policy P] [--csv OUT] [--json]

OPTIONS:
    --image FILE      8-bit or 16-bit grayscale PNG/JPEG (colour is converted to luma)
    --method M        max | max-plateau | trsh | cog | cog-bg | gauss3 | gauss   (default cog)
                      cog-bg subtracts the threshold; gauss is the least-squares Gaussian fit
    --threshold T     intensity threshold in sample units (default 120)
    --aoi x0,y0,w,h   area of interest (pixels); default the whole image
    --min-width N     narrowest accepted run, pixels (default 1)
    --max-width N     widest accepted run, pixels (default 64)
    --policy P        strongest | widest | track  (several runs in a column; default strongest)
    --csv OUT         write u,v,intensity,width for valid columns to OUT
    --json            print one JSON object: {\"image\", \"width\", \"height\", \"valid\",
                      \"columns\": [{\"u\", \"v\", \"intensity\", \"width\", \"peaks\"}]}
    -h, --help        this text

Rows are 0-based with v = 0 at the centre of the top row.";

struct Args {
    image: String,
    params: ProfileParams,
    csv: Option<String>,
    json: bool,
}

fn parse_args() -> Result<Option<Args>, String> {
    let mut image = None;
    let mut params = ProfileParams::default();
    let (mut csv, mut json) = (None, false);
    let mut it = std::env::args().skip(1);
    let num = |s: Option<String>, name: &str| -> Result<usize, String> {
        s.ok_or(format!("{name} needs a value"))?
            .parse()
            .map_err(|e| format!("{name}: {e}"))
    };
    while let Some(a) = it.next() {
        match a.as_str() {
            "-h" | "--help" => return Ok(None),
            "--image" => image = Some(it.next().ok_or("--image needs a value")?),
            "--threshold" => params.threshold = num(it.next(), "--threshold")? as u32,
            "--min-width" => params.min_width = num(it.next(), "--min-width")?,
            "--max-width" => params.max_width = num(it.next(), "--max-width")?,
            "--method" => {
                params.method = match it.next().as_deref() {
                    Some("max") => Method::Max { plateau_centre: false },
                    Some("max-plateau") => Method::Max { plateau_centre: true },
                    Some("trsh") => Method::Threshold,
                    Some("cog") => Method::Cog {
                        background: Background::None,
                    },
                    Some("cog-bg") => Method::Cog {
                        background: Background::Threshold,
                    },
                    Some("gauss3") => Method::GaussianThreePoint,
                    Some("gauss") => Method::GaussianFit { margin: 2 },
                    other => return Err(format!("unknown --method {other:?} (see --help)")),
                }
            }
            "--policy" => {
                params.peak_policy = match it.next().as_deref() {
                    Some("strongest") => PeakPolicy::Strongest,
                    Some("widest") => PeakPolicy::Widest,
                    Some("track") => PeakPolicy::NearestToPrevious { max_jump: 4.0 },
                    other => return Err(format!("unknown --policy {other:?} (see --help)")),
                }
            }
            "--aoi" => {
                let text = it.next().ok_or("--aoi needs x0,y0,w,h")?;
                let v: Vec<usize> = text
                    .split(',')
                    .map(|s| s.trim().parse().map_err(|e| format!("--aoi {s:?}: {e}")))
                    .collect::<Result<_, _>>()?;
                let [x, y, width, height] = v[..] else {
                    return Err("--aoi needs four values x0,y0,w,h".into());
                };
                params.aoi = Some(Aoi { x, y, width, height });
            }
            "--csv" => csv = Some(it.next().ok_or("--csv needs a file")?),
            "--json" => json = true,
            other => return Err(format!("unknown argument {other:?} (see --help)")),
        }
    }
    let image = image.ok_or("missing --image (see --help)")?;
    Ok(Some(Args {
        image,
        params,
        csv,
        json,
    }))
}

fn run(args: &Args) -> Result<(), String> {
    let decoded = image::open(&args.image).map_err(|e| format!("{}: {e}", args.image))?;
    let mut extractor = ProfileExtractor::new(args.params).map_err(|e| e.to_string())?;
    let (w, h) = (decoded.width() as usize, decoded.height() as usize);
    let mut out = vec![ColumnResult::default(); w];
    let summary = if decoded.color() == image::ColorType::L16 || decoded.color() == image::ColorType::La16 {
        let buf = decoded.into_luma16();
        let view = ImageView::new(buf.as_raw(), w, h, w).map_err(|e| e.to_string())?;
        extractor.extract(&view, &mut out)
    } else {
        let buf = decoded.into_luma8();
        let view = ImageView::new(buf.as_raw(), w, h, w).map_err(|e| e.to_string())?;
        extractor.extract(&view, &mut out)
    }
    .map_err(|e| e.to_string())?;
    let valid: Vec<(usize, &ColumnResult)> = out.iter().enumerate().filter(|(_, c)| c.is_valid()).collect();
    if let Some(path) = &args.csv {
        let mut text = String::from("u,v,intensity,width\n");
        for (u, c) in &valid {
            text.push_str(&format!("{u},{:.6},{},{:.4}\n", c.row, c.intensity, c.width));
        }
        std::fs::write(path, text).map_err(|e| format!("{path}: {e}"))?;
    }
    if args.json {
        let cols: Vec<String> = valid
            .iter()
            .map(|(u, c)| {
                format!(
                    "{{\"u\":{u},\"v\":{},\"intensity\":{},\"width\":{},\"peaks\":{}}}",
                    c.row, c.intensity, c.width, c.peaks
                )
            })
            .collect();
        println!(
            "{{\"image\":{:?},\"width\":{w},\"height\":{h},\"valid\":{},\"columns\":[{}]}}",
            args.image,
            summary.valid,
            cols.join(",")
        );
    } else {
        println!(
            "{}: {w} × {h}, {} of {} columns valid, {} with several runs",
            args.image, summary.valid, summary.columns, summary.multi_peak
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    cli::run_cli(HELP, parse_args, run)
}
