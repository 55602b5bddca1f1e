//! The bench's CSV, its columns declared once in [`COLUMNS`]: the writer
//! takes each column's name and cell from there, the reader checks its
//! header against it, and `scripts/accuracy_tables.py` takes a row's
//! configuration from the columns before [`FIRST_MEASURE`] (a test holds
//! the configuration columns there), so a new sweep axis is one entry here.

use std::collections::HashMap;

use super::sweep::{Reference, Row, Scheme};
use super::timing::{self, Timing};
use crate::metric::{self, Comparison};
use crate::model::Lobe;
use crate::scene::ModelChoice;

/// Whether [`parse`] reads a column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Read {
    /// Read; a CSV without it is refused.
    Needed,
    /// Read where present (older CSVs lack it).
    Optional,
    /// Written only (derived or informational).
    No,
}

/// One column: its name, whether it is part of a row's configuration (what
/// tells two rows of one run apart), whether the reader reads it, and its cell.
pub struct Column {
    /// The header's name.
    pub name: &'static str,
    /// Part of the configuration: scheme, model, tessellation, lobe, n, size.
    pub config: bool,
    /// Whether [`parse`] reads it.
    pub read: Read,
    /// The cell of a row.
    cell: fn(&Row) -> String,
}

/// The first column that is a measurement, not configuration: everything
/// before it tells rows apart (`scripts/accuracy_tables.py` relies on it).
pub const FIRST_MEASURE: &str = "gpu_ms_median";

/// A cell that only shaded rows (not floors) have.
fn shaded(r: &Row, f: impl Fn(&Row, &Comparison) -> String) -> String {
    r.error.map(|e| f(r, &e)).unwrap_or_default()
}

macro_rules! column {
    ($name:literal, $config:literal, $read:ident, $cell:expr) => {
        Column {
            name: $name,
            config: $config,
            read: Read::$read,
            cell: $cell,
        }
    };
}

/// Every column, in the order they are written.
pub const COLUMNS: &[Column] = &[
    column!("scheme", true, Needed, |r| r.scheme.name().into()),
    column!("model", true, Needed, |r| r.model.name().into()),
    column!("segments", true, Needed, |r| r.segments.to_string()),
    column!("triangles", true, Needed, |r| r.triangles.to_string()),
    column!("shininess", true, Needed, |r| shaded(r, |r, _| r
        .shininess
        .to_string())),
    column!("specular", true, Optional, |r| shaded(r, |r, _| r
        .specular
        .name()
        .into())),
    // A file name may hold a comma: the cell has none.
    column!("user_model", true, Optional, |r| r
        .user_model
        .as_deref()
        .unwrap_or_default()
        .replace(|c: char| c == ',' || c.is_control(), "_")),
    column!("conventions", true, Optional, |r| r
        .conventions
        .map_or("", |c| c.name())
        .to_string()),
    column!("width", true, Needed, |r| r.width.to_string()),
    column!("height", true, Needed, |r| r.height.to_string()),
    column!("gpu_ms_median", false, Needed, |r| format!(
        "{:.5}",
        r.timing.median_ms
    )),
    column!("gpu_ms_p10", false, Needed, |r| format!(
        "{:.5}",
        r.timing.p10_ms
    )),
    column!("gpu_ms_p90", false, Needed, |r| format!(
        "{:.5}",
        r.timing.p90_ms
    )),
    column!("round_spread", false, Needed, |r| format!(
        "{:.6}",
        r.timing.round_spread
    )),
    column!("unstable", false, No, |r| r.timing.unstable().to_string()),
    column!("time_source", false, Needed, |r| r
        .timing
        .source
        .name()
        .into()),
    column!("floor_ms", false, Needed, |r| format!(
        "{:.5}",
        r.floor.median_ms
    )),
    column!("floor_p10", false, Needed, |r| format!(
        "{:.5}",
        r.floor.p10_ms
    )),
    column!("floor_p90", false, Needed, |r| format!(
        "{:.5}",
        r.floor.p90_ms
    )),
    column!("ratio_to_floor", false, No, |r| format!("{:.4}", r.ratio())),
    column!("ratio_spread", false, Needed, |r| format!(
        "{:.6}",
        r.ratio_spread
    )),
    column!("ratio_unstable", false, No, |r| r
        .ratio_unstable()
        .to_string()),
    column!("ratio_ci_low", false, No, |r| r
        .ratio_interval
        .map_or(String::new(), |(lo, _)| format!("{lo:.4}"))),
    column!("ratio_ci_high", false, No, |r| r
        .ratio_interval
        .map_or(String::new(), |(_, hi)| format!("{hi:.4}"))),
    column!("ratio_converged", false, No, |r| r
        .ratio_converged()
        .to_string()),
    column!("below_floor", false, No, |r| r.below_floor().to_string()),
    column!("reference", false, Needed, |r| r.reference.name().into()),
    column!("reference_pixels", false, Needed, |r| r
        .reference_pixels
        .to_string()),
    column!("shading_pixels", false, Needed, |r| shaded(r, |_, e| e
        .shading
        .count
        .to_string())),
    column!("shading_mean_levels", false, Needed, |r| shaded(
        r,
        |_, e| format!("{:.4}", e.shading.mean)
    )),
    column!("shading_p99_levels", false, Needed, |r| shaded(
        r,
        |_, e| format!("{:.3}", e.shading.p99)
    )),
    column!("shading_max_levels", false, Needed, |r| shaded(
        r,
        |_, e| format!("{:.3}", e.shading.max)
    )),
    column!("geometric_pixels", false, Needed, |r| shaded(r, |_, e| e
        .geometric_pixels()
        .to_string())),
    column!("geometric_fraction", false, No, |r| shaded(
        r,
        |r, _| format!("{:.5}", r.geometric_fraction())
    )),
    column!("highlight_peak_error_levels", false, Needed, |r| shaded(
        r,
        |r, _| format!("{:.2}", r.highlight_peak_error)
    )),
    column!("highlight_captured", false, No, |r| shaded(r, |r, _| r
        .highlight_captured()
        .to_string())),
    column!("vertex_invocations", false, No, |r| r
        .invocations
        .map(|i| i.vertex.to_string())
        .unwrap_or_default()),
    column!("fragment_invocations", false, No, |r| r
        .invocations
        .map(|i| i.fragment.to_string())
        .unwrap_or_default()),
];

/// The CSV: a header of [`COLUMNS`]' names, then one line per row.
pub fn write(rows: &[Row]) -> String {
    let header: Vec<&str> = COLUMNS.iter().map(|c| c.name).collect();
    let mut out = header.join(",");
    out.push('\n');
    for r in rows {
        let cells: Vec<String> = COLUMNS.iter().map(|c| (c.cell)(r)).collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// A CSV written by [`write()`] that can't be read back.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CsvError {
    /// No header line.
    #[error("the CSV is empty")]
    Empty,
    /// A column the reader needs is missing.
    #[error("the CSV has no column {0}")]
    MissingColumn(&'static str),
    /// A cell is not what its column holds.
    #[error("line {line}: column {column} is '{value}', {expected}")]
    BadCell {
        /// 1-based line number.
        line: usize,
        /// The column's name.
        column: &'static str,
        /// The cell.
        value: String,
        /// What it should be.
        expected: &'static str,
    },
}

/// One CSV line, read by column name.
struct Cells<'a> {
    line: usize,
    header: &'a HashMap<&'static str, usize>,
    fields: Vec<&'a str>,
}

impl Cells<'_> {
    fn text(&self, column: &'static str) -> &str {
        debug_assert!(
            COLUMNS.iter().any(|c| c.name == column),
            "{column} is not a declared column"
        );
        self.header
            .get(column)
            .and_then(|&k| self.fields.get(k))
            .copied()
            .unwrap_or("")
    }

    fn bad(&self, column: &'static str, expected: &'static str) -> CsvError {
        CsvError::BadCell {
            line: self.line,
            column,
            value: self.text(column).to_string(),
            expected,
        }
    }

    fn num(&self, column: &'static str) -> Result<f64, CsvError> {
        self.text(column)
            .parse()
            .map_err(|_| self.bad(column, "not a number"))
    }

    fn error(&self) -> Result<Comparison, CsvError> {
        Ok(Comparison {
            shading: metric::ErrorStats {
                count: self.num("shading_pixels")? as usize,
                mean: self.num("shading_mean_levels")?,
                p99: self.num("shading_p99_levels")?,
                max: self.num("shading_max_levels")?,
            },
            only_in_image: self.num("geometric_pixels")? as usize,
            only_in_reference: 0,
        })
    }

    fn source(&self) -> timing::TimeSource {
        if self.text("time_source") == "cpu-wall" {
            timing::TimeSource::CpuWall
        } else {
            timing::TimeSource::GpuTimestamps
        }
    }

    fn timing(&self) -> Result<Timing, CsvError> {
        Ok(Timing {
            median_ms: self.num("gpu_ms_median")?,
            p10_ms: self.num("gpu_ms_p10")?,
            p90_ms: self.num("gpu_ms_p90")?,
            round_spread: self.num("round_spread")?,
            frames: 0,
            source: self.source(),
        })
    }

    /// The floor's spread across rounds is its own row's; here it is unknown.
    fn floor(&self) -> Result<Timing, CsvError> {
        Ok(Timing {
            median_ms: self.num("floor_ms")?,
            p10_ms: self.num("floor_p10")?,
            p90_ms: self.num("floor_p90")?,
            round_spread: f64::NAN,
            frames: 0,
            source: self.source(),
        })
    }

    /// Older CSVs have no specular column: their rows are Phong's.
    fn specular(&self) -> Result<Lobe, CsvError> {
        match self.text("specular") {
            "" => Ok(Lobe::Phong),
            t => Lobe::from_name(t).ok_or_else(|| self.bad("specular", "a specular lobe's name")),
        }
    }

    fn reference(&self) -> Result<Reference, CsvError> {
        [Reference::Analytic, Reference::Mesh]
            .into_iter()
            .find(|r| r.name() == self.text("reference"))
            .ok_or_else(|| self.bad("reference", "expected analytic-surface or mesh-f64-phong"))
    }

    fn model(&self) -> Result<ModelChoice, CsvError> {
        let segments = self.num("segments")? as u32;
        match self.text("model") {
            "sphere" => Ok(ModelChoice::Sphere { segments }),
            "torus" => Ok(ModelChoice::Torus { segments }),
            "seed" => Ok(ModelChoice::SeedTorus),
            "file" => Ok(ModelChoice::Imported),
            _ => Err(self.bad("model", "expected sphere, torus, seed or file")),
        }
    }

    fn row(&self) -> Result<Row, CsvError> {
        let scheme = Scheme::from_name(self.text("scheme"))
            .ok_or_else(|| self.bad("scheme", "expected flat, gouraud, phong or floor-SCHEME"))?;
        let error = match scheme {
            Scheme::Floor(_) => None,
            Scheme::Shaded(_) => Some(self.error()?),
        };
        let shaded = |v: Result<f64, CsvError>| -> Result<f64, CsvError> {
            if error.is_some() { v } else { Ok(f64::NAN) }
        };
        let model = self.model()?;
        Ok(Row {
            scheme,
            model,
            segments: model.segments().unwrap_or(0),
            triangles: self.num("triangles")? as usize,
            shininess: shaded(self.num("shininess"))? as f32,
            specular: self.specular()?,
            user_model: Some(self.text("user_model"))
                .filter(|t| !t.is_empty())
                .map(str::to_string),
            conventions: crate::model::conventions::ConventionSet::from_name(
                self.text("conventions"),
            ),
            width: self.num("width")? as u32,
            height: self.num("height")? as u32,
            timing: self.timing()?,
            floor: self.floor()?,
            ratio_spread: self.num("ratio_spread")?,
            ratio_interval: None,
            invocations: None,
            reference: self.reference()?,
            error,
            reference_pixels: self.num("reference_pixels")? as usize,
            highlight_peak_error: shaded(self.num("highlight_peak_error_levels"))?,
        })
    }
}

/// Reads a CSV written by [`write()`] back into rows (the tests read the
/// bench's output this way). Every column [`COLUMNS`] marks as read must be
/// in the header, but one marked optional (absent from older CSVs).
pub fn parse(text: &str) -> Result<Vec<Row>, CsvError> {
    let mut lines = text.lines();
    let names: Vec<&str> = lines.next().ok_or(CsvError::Empty)?.split(',').collect();
    let mut header = HashMap::new();
    for column in COLUMNS {
        match (names.iter().position(|h| *h == column.name), column.read) {
            (Some(k), Read::Needed | Read::Optional) => {
                header.insert(column.name, k);
            }
            (None, Read::Needed) => return Err(CsvError::MissingColumn(column.name)),
            _ => {}
        }
    }
    lines
        .enumerate()
        .map(|(i, line)| {
            Cells {
                line: i + 2,
                header: &header,
                fields: line.split(',').collect(),
            }
            .row()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_configuration_columns_come_first_and_end_at_the_first_measure() {
        let first = COLUMNS
            .iter()
            .position(|c| c.name == FIRST_MEASURE)
            .unwrap();
        assert!(
            COLUMNS[..first].iter().all(|c| c.config),
            "a measure before {FIRST_MEASURE}"
        );
        assert!(
            COLUMNS[first..].iter().all(|c| !c.config),
            "a configuration column after it"
        );
        let names: Vec<&str> = COLUMNS.iter().map(|c| c.name).collect();
        let mut unique = names.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), names.len(), "a name declared twice");
        assert!(
            names[..first].contains(&"specular"),
            "the lobe tells rows apart"
        );
    }
}
