//! Extracts the laser stripe of every column of one image.
//!
//! ```text
//! cargo run --release --example extract_profile -- --image FILE --method cog --threshold 120 [--aoi x0,y0,w,h] [--csv out.csv [--force]] [--json]
//! ```

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use weldscan::profile::{
    Aoi, ColumnResult, ColumnStatus, ImageView, Method, PeakPolicy, ProfileExtractor, ProfileParams,
};

mod cli;

const HELP: &str = "\
extract_profile: sub-pixel laser-stripe centre per image column

USAGE:
    extract_profile --image FILE [--method M] [--threshold T] [--aoi x0,y0,w,h]
                    [--min-width N] [--max-width N] [--policy P] [--csv OUT] [--force] [--json]

OPTIONS:
    --image FILE      8-bit or 16-bit grayscale PNG/JPEG (colour is converted to luma)
    --method M        max | max-plateau | trsh | cog | cog-bg | gauss3 | gauss   (default cog)
                      cog-bg subtracts the threshold; gauss is the least-squares Gaussian fit.
                      On a saturated (flat-topped) stripe every method but max reports
                      the centre of the plateau
    --threshold T     intensity threshold in sample units, 1 to 65535 (at most 255 for
                      8-bit images); default 120 for 8-bit images and 120 × 257 = 30840
                      for 16-bit images (the same fraction of full scale)
    --aoi x0,y0,w,h   area of interest (pixels); default the whole image
    --min-width N     narrowest accepted run, pixels, 1 to 65535 (default 1)
    --max-width N     widest accepted run, pixels, min-width to 65535 (default 64)
    --policy P        strongest | widest | track  (several runs in a column; default strongest)
    --csv OUT         write u,v,intensity,width for valid columns to OUT (calibrate_laser_plane
                      --laser reads it); OUT must not be the image
    --force           replace an existing --csv file
    --json            print one JSON object: {\"image\", \"width\", \"height\", \"valid\",
                      \"columns\": [{\"u\", \"v\", \"intensity\", \"width\", \"peaks\"}]}
    -h, --help        this text

Rows are 0-based with v = 0 at the centre of the top row. When no column is valid, a
hint on standard error says why (no pixel reached the threshold, runs too wide, ...).";

/// The default threshold of 8-bit images (sample units).
const DEFAULT_THRESHOLD_8BIT: u32 = 120;

/// Largest width limit accepted from the command line (pixels).
const MAX_WIDTH_LIMIT: usize = 65535;

struct Args {
    image: PathBuf,
    params: ProfileParams,
    /// `--threshold` was given (else the default is scaled to the bit depth).
    threshold_given: bool,
    csv: Option<PathBuf>,
    force: bool,
    json: bool,
}

fn parse_args() -> Result<Option<Args>, String> {
    let mut image = None;
    let mut params = ProfileParams {
        threshold: DEFAULT_THRESHOLD_8BIT,
        ..Default::default()
    };
    let (mut csv, mut json, mut force, mut threshold_given) = (None, false, false, false);
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        match a.as_str() {
            "-h" | "--help" => return Ok(None),
            "--image" => image = Some(PathBuf::from(cli::value(&mut it, "--image", "a file")?)),
            "--threshold" => {
                let t = cli::value(&mut it, "--threshold", "a value")?;
                params.threshold = cli::count_in("--threshold", &t, 1, u16::MAX as usize)? as u32;
                threshold_given = true;
            }
            "--min-width" => {
                let t = cli::value(&mut it, "--min-width", "a value")?;
                params.min_width = cli::count_in("--min-width", &t, 1, MAX_WIDTH_LIMIT)?;
            }
            "--max-width" => {
                let t = cli::value(&mut it, "--max-width", "a value")?;
                params.max_width = cli::count_in("--max-width", &t, 1, MAX_WIDTH_LIMIT)?;
            }
            "--method" => {
                let name = cli::value(&mut it, "--method", "a name")?;
                params.method = Method::from_name(&name)
                    .ok_or_else(|| format!("unknown --method \"{name}\": use {}", Method::NAMES))?;
            }
            "--policy" => {
                params.peak_policy = match cli::value(&mut it, "--policy", "a name")?.as_str() {
                    "strongest" => PeakPolicy::Strongest,
                    "widest" => PeakPolicy::Widest,
                    "track" => PeakPolicy::NearestToPrevious { max_jump: 4.0 },
                    other => return Err(format!("unknown --policy \"{other}\": use strongest, widest or track")),
                }
            }
            "--aoi" => {
                let text = cli::value(&mut it, "--aoi", "x0,y0,w,h")?;
                let v: Vec<usize> = text
                    .split(',')
                    .map(|s| s.trim().parse::<usize>())
                    .collect::<Result<_, _>>()
                    .map_err(|_| {
                        format!("--aoi {text}: needs four whole numbers x0,y0,w,h, each 0 or more (pixels)")
                    })?;
                let [x, y, width, height] = v[..] else {
                    return Err(format!("--aoi {text}: needs four whole numbers x0,y0,w,h"));
                };
                if width == 0 || height == 0 {
                    return Err(format!("--aoi {text}: width and height must be at least 1"));
                }
                params.aoi = Some(Aoi { x, y, width, height });
            }
            "--csv" => csv = Some(PathBuf::from(cli::value(&mut it, "--csv", "a file")?)),
            "--force" => force = true,
            "--json" => json = true,
            other => return Err(format!("unknown argument \"{other}\" (see --help)")),
        }
    }
    if params.max_width < params.min_width {
        return Err(format!(
            "--max-width {} is below --min-width {}: the widest accepted run cannot be narrower than the narrowest",
            params.max_width, params.min_width
        ));
    }
    let image = image.ok_or("missing --image (see --help)")?;
    Ok(Some(Args {
        image,
        params,
        threshold_given,
        csv,
        force,
        json,
    }))
}

/// A hint for an extraction without any valid column: what the columns
/// say, and what to change.
fn no_stripe_hint(out: &[ColumnResult], params: &ProfileParams, sixteen_bit: bool) -> String {
    let count = |s: ColumnStatus| out.iter().filter(|c| c.status == s).count();
    let (none, narrow, wide, failed) = (
        count(ColumnStatus::NoStripe),
        count(ColumnStatus::TooNarrow),
        count(ColumnStatus::TooWide),
        count(ColumnStatus::FitFailed),
    );
    let depth = if sixteen_bit {
        "the image is 16-bit: the threshold is in 16-bit units, 0 to 65535"
    } else {
        "the image is 8-bit: the threshold is in 8-bit units, 0 to 255"
    };
    let mut hint = format!(
        "no valid column: {none} without a pixel at or above threshold {}, {narrow} with runs narrower than {} px, \
         {wide} with runs wider than {} px, {failed} where the sub-pixel estimate failed; {depth}",
        params.threshold, params.min_width, params.max_width
    );
    if wide >= none.max(narrow).max(failed) && wide > 0 {
        hint.push_str("; runs too wide: raise --threshold above the background, or raise --max-width");
    } else if none > 0 {
        hint.push_str("; lower --threshold, or check --aoi");
    } else if narrow > 0 {
        hint.push_str("; lower --min-width");
    }
    hint
}

fn run(args: &Args) -> Result<(), String> {
    let outputs: Vec<&Path> = args.csv.iter().map(PathBuf::as_path).collect();
    cli::check_outputs(&outputs, &[&args.image], args.force)?;
    let decoded = image::open(&args.image).map_err(|e| format!("{}: {e}", args.image.display()))?;
    let sixteen_bit = matches!(decoded.color(), image::ColorType::L16 | image::ColorType::La16);
    let mut params = args.params;
    if sixteen_bit && !args.threshold_given {
        params.threshold = DEFAULT_THRESHOLD_8BIT * 257;
    }
    let mut extractor = ProfileExtractor::new(params).map_err(|e| e.to_string())?;
    let (w, h) = (decoded.width() as usize, decoded.height() as usize);
    let mut out = vec![ColumnResult::default(); w];
    let summary = if sixteen_bit {
        let buf = decoded.into_luma16();
        let view = ImageView::new(buf.as_raw(), w, h, w).map_err(|e| e.to_string())?;
        extractor.extract(&view, &mut out)
    } else {
        let buf = decoded.into_luma8();
        let view = ImageView::new(buf.as_raw(), w, h, w).map_err(|e| e.to_string())?;
        extractor.extract(&view, &mut out)
    }
    .map_err(|e| format!("{}: {e}", args.image.display()))?;
    let valid: Vec<(usize, &ColumnResult)> = out.iter().enumerate().filter(|(_, c)| c.is_valid()).collect();
    if summary.valid == 0 {
        eprintln!(
            "warning: {}: {}",
            args.image.display(),
            no_stripe_hint(&out, &params, sixteen_bit)
        );
    }
    if let Some(path) = &args.csv {
        let mut text = String::from("u,v,intensity,width\n");
        for (u, c) in &valid {
            text.push_str(&format!("{u},{:.6},{},{:.4}\n", c.row, c.intensity, c.width));
        }
        cli::write_atomic(path, text.as_bytes())?;
    }
    let name = args.image.display().to_string();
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
            "{{\"image\":{},\"width\":{w},\"height\":{h},\"valid\":{},\"columns\":[{}]}}",
            serde_json::Value::from(name),
            summary.valid,
            cols.join(",")
        );
    } else {
        println!(
            "{name}: {w} × {h}, {} of {} columns valid, {} with several runs",
            summary.valid, summary.columns, summary.multi_peak
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    cli::run_cli(HELP, parse_args, run)
}
