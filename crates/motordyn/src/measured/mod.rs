//! Measured displacement records: CSV/TSV with or without a header, MATLAB .mat v5,
//! and the sidecar `FILE.toml` with the record's operating point. Values are converted to SI (m)
//! on import; a record that cannot be analysed is a clear error, never a guess.

pub mod calibrate;
pub mod compare;
pub mod diagnose;
pub mod files;
pub mod nonstationary;

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

use crate::analysis::{Axis, Quantity};
pub use crate::error::RecordError;
use crate::error::Setting;

/// Units a record's analysed column may carry: lengths for a shaft displacement, forces for the
/// force on a bearing (the housing's signal, docs/model.md §7.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RecordUnit {
    /// Metres.
    M,
    /// Millimetres.
    Mm,
    /// Micrometres.
    Um,
    /// Newtons.
    N,
    /// Kilonewtons.
    Kn,
}

impl RecordUnit {
    /// Read a unit name: `m`, `mm`, `um` (also `µm`, `micron`, `microns`), `n` or `kn`, in any
    /// case.
    pub(crate) fn parse(s: &str) -> Result<Self, RecordError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "m" => Ok(RecordUnit::M),
            "mm" => Ok(RecordUnit::Mm),
            "um" | "µm" | "micron" | "microns" => Ok(RecordUnit::Um),
            "n" => Ok(RecordUnit::N),
            "kn" => Ok(RecordUnit::Kn),
            _ => Err(RecordError::Unit {
                unit: s.to_string(),
            }),
        }
    }

    /// SI units (m or N) per unit.
    pub(crate) fn to_si(self) -> f64 {
        match self {
            RecordUnit::M | RecordUnit::N => 1.0,
            RecordUnit::Mm => 1e-3,
            RecordUnit::Um => 1e-6,
            RecordUnit::Kn => 1e3,
        }
    }

    /// What a column in this unit measures.
    pub(crate) fn quantity(self) -> Quantity {
        match self {
            RecordUnit::M | RecordUnit::Mm | RecordUnit::Um => Quantity::Displacement,
            RecordUnit::N | RecordUnit::Kn => Quantity::Force,
        }
    }

    /// The unit a column name carries: `y_um`, `y_mm`, `y (mm)`, `y[um]`, `fby_n`.
    fn from_name(name: &str) -> Option<Self> {
        let n = normalized(name);
        let (_, suffix) = n.rsplit_once('_')?;
        UNIT_SUFFIXES
            .contains(&suffix)
            .then(|| Self::parse(suffix).ok())
            .flatten()
    }
}

/// The units a column's name may end with (`y_um`, `fby_n`).
const UNIT_SUFFIXES: [&str; 6] = ["um", "µm", "mm", "m", "n", "kn"];

/// Metadata beside a record: `FILE.csv` pairs with `FILE.toml`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sidecar {
    /// Nominal rotor speed of the record, in rpm.
    pub speed_rpm: Option<f64>,
    /// Supply frequency of the record, in Hz.
    pub supply_frequency_hz: Option<f64>,
    /// Temperature of the rig, in °C, prescribed for balls and core when the model is run beside it.
    pub temperature_c: Option<f64>,
    /// Sample rate, in Hz, for a record without a time column (checked against one if both exist).
    pub sample_rate_hz: Option<f64>,
    /// The column to analyse (default `y`): a shaft displacement, or the force on a bearing
    /// (`fby_n`, read by `diagnose` alone); a name starting with `x` (`fbx`) is horizontal.
    pub column: Option<String>,
    /// The column's unit (m, mm, um, N, kN), for a column whose name does not carry it.
    pub unit: Option<String>,
}

impl Sidecar {
    /// The sidecar of `record`, if one exists.
    pub(crate) fn for_record(record: &Path) -> Result<Option<Sidecar>, RecordError> {
        let path = record.with_extension("toml");
        if !path.exists() || path == record {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&path).map_err(|e| RecordError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        toml::from_str(&text)
            .map(Some)
            .map_err(|e| RecordError::Format {
                path: path.display().to_string(),
                message: e.message().to_string(),
            })
    }

    /// Flags override the sidecar: fields of `over` that are set win.
    pub(crate) fn overridden_by(self, over: &Sidecar) -> Sidecar {
        Sidecar {
            speed_rpm: over.speed_rpm.or(self.speed_rpm),
            supply_frequency_hz: over.supply_frequency_hz.or(self.supply_frequency_hz),
            temperature_c: over.temperature_c.or(self.temperature_c),
            sample_rate_hz: over.sample_rate_hz.or(self.sample_rate_hz),
            column: over.column.clone().or(self.column),
            unit: over.unit.clone().or(self.unit),
        }
    }
}

/// A measured record in SI units, its signals by axis (docs/model.md §0): the analysed column
/// on its axis ([`MeasuredRecord::analysed_axis`]), and the horizontal column paired with a
/// vertical one when the record has it. The columns are shaft displacements (m), or the forces
/// on a bearing (N) when the analysed column's unit is a force.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeasuredRecord {
    /// The file it was read from.
    pub path: PathBuf,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Time of the first sample, s (0 without a time column).
    pub start_time_s: f64,
    /// Horizontal signal, m or N: the analysed column when it is horizontal, else the `x…`
    /// (`fbx…`) column paired with the vertical one, when the record has it.
    pub x: Option<Vec<f64>>,
    /// Vertical signal, m or N: the analysed column unless it is horizontal.
    pub y: Option<Vec<f64>>,
    /// What the columns measure.
    pub quantity: Quantity,
    /// The analysed column's name in the file (the one asked for when the file has no header).
    pub column_name: String,
    /// The record's metadata after flags overrode the sidecar.
    pub meta: Sidecar,
    /// The shaft angle of each sample, rad: a `shaft_angle_rad` column (a simulated
    /// transient's), for order tracking (docs/model.md §11.3).
    pub shaft_angle_rad: Option<Vec<f64>>,
    /// A once-per-revolution tacho column (`tacho…`, `keyphasor…`), in its own unit.
    pub tacho: Option<Vec<f64>>,
}

/// Whether a column of that name is horizontal: its name starts with `x`, or with `fbx` for the
/// force on a bearing.
fn is_horizontal(column: Option<&str>) -> bool {
    column.is_some_and(|c| {
        let c = c.trim().to_ascii_lowercase();
        c.starts_with('x') || c.starts_with("fbx")
    })
}

impl MeasuredRecord {
    /// Whether the analysed column is a horizontal displacement: a `column` whose name starts
    /// with `x`. It is then the record's x, compared with the model's x.
    pub(crate) fn horizontal(&self) -> bool {
        is_horizontal(self.meta.column.as_deref())
    }

    /// The axis of the analysed column: x for a horizontal one, else y.
    pub fn analysed_axis(&self) -> Axis {
        if self.horizontal() {
            Axis::X
        } else {
            Axis::Y
        }
    }

    /// The displacement on `axis`, m, if the record has it.
    pub fn signal(&self, axis: Axis) -> Option<&[f64]> {
        match axis {
            Axis::X => self.x.as_deref(),
            Axis::Y => self.y.as_deref(),
        }
    }

    /// The analysed column, m (`None` only for a record built without it).
    pub fn analysed(&self) -> Option<&[f64]> {
        self.signal(self.analysed_axis())
    }

    /// Samples in the record.
    pub fn samples(&self) -> usize {
        self.x.as_ref().or(self.y.as_ref()).map_or(0, Vec::len)
    }
}

impl Table {
    /// The file line (1-based) of value `i`.
    fn line(&self, i: usize) -> usize {
        let at = self.row_lines.partition_point(|&(k, _)| k <= i);
        self.row_lines
            .get(at.wrapping_sub(1))
            .map_or(i + 1, |&(k, line)| line + (i - k))
    }
}

struct Table {
    names: Option<Vec<String>>,
    columns: Vec<Vec<f64>>,
    /// Where the values sit in the file, so that errors name the line a user sees: (value
    /// index, file line) at the first value and after every skipped comment or blank line.
    row_lines: Vec<(usize, usize)>,
}

/// What a delimited record's first pass finds: its first line of content (which sets the
/// delimiter) and its line count (which sizes the columns).
struct TextLayout {
    first: Option<String>,
    lines: usize,
}

fn is_content(line: &str) -> bool {
    let line = line.trim_start_matches('\u{feff}').trim();
    !line.is_empty() && !line.starts_with('#')
}

impl TextLayout {
    fn of_text(text: &str) -> Self {
        TextLayout {
            first: text.lines().find(|l| is_content(l)).map(str::to_string),
            lines: text.bytes().filter(|&b| b == b'\n').count() + 1,
        }
    }

    /// One streaming pass over a file, holding one line at a time.
    fn of_file(path: &Path) -> Result<Self, RecordError> {
        use std::io::BufRead;
        let io = |e: std::io::Error| RecordError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        let mut reader = std::io::BufReader::new(std::fs::File::open(path).map_err(io)?);
        let (mut first, mut lines, mut line) = (None, 1, Vec::new());
        loop {
            line.clear();
            if reader.read_until(b'\n', &mut line).map_err(io)? == 0 {
                break;
            }
            if first.is_none() {
                let text = String::from_utf8_lossy(&line);
                if is_content(&text) {
                    first = Some(text.trim_end_matches(['\r', '\n']).to_string());
                }
            }
            if line.last() == Some(&b'\n') {
                lines += 1;
            }
        }
        Ok(TextLayout { first, lines })
    }
}

fn parse_delimited(
    path: &Path,
    source: impl std::io::Read,
    layout: &TextLayout,
) -> Result<Table, RecordError> {
    let p = || path.display().to_string();
    let first = layout.first.as_deref().ok_or_else(|| RecordError::Format {
        path: p(),
        message: "the file is empty".into(),
    })?;
    // A semicolon before a comma: semicolon files often write decimal commas.
    let delimiter = if first.contains('\t') {
        b'\t'
    } else if first.contains(';') {
        b';'
    } else if first.contains(',') {
        b','
    } else {
        b' '
    };
    let mut reader = csv::ReaderBuilder::new()
        .delimiter(delimiter)
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(source);
    // Comment lines (a `#` first, after blanks) and blank lines are skipped here rather than by
    // the parser, which knows only a `#` in the first column; the line of each record is kept.
    let mut rows = reader.records().filter_map(|row| match row {
        Ok(row) => {
            let first = row.get(0).unwrap_or("").trim_start_matches('\u{feff}');
            let blank = row.iter().all(|f| f.trim().is_empty());
            (!(blank || first.starts_with('#'))).then(|| {
                let line = row.position().map_or(0, |p| p.line() as usize);
                Ok((line, row))
            })
        }
        Err(e) => Some(Err(e)),
    });
    let (head_line, head) = rows
        .next()
        .ok_or_else(|| RecordError::Format {
            path: p(),
            message: "the file is empty".into(),
        })?
        .map_err(|e| RecordError::Format {
            path: p(),
            message: e.to_string(),
        })?;
    // Runs of spaces make empty fields, and a trailing delimiter one more: neither is a column.
    let fields_of = |row: &csv::StringRecord| {
        let mut f: Vec<String> = row
            .iter()
            .filter(|f| !(delimiter == b' ' && f.is_empty()))
            .map(|f| f.trim_start_matches('\u{feff}').to_string())
            .collect();
        while f.last().is_some_and(|l| l.is_empty()) {
            f.pop();
        }
        f
    };
    let head = fields_of(&head);
    // Semicolon files often carry decimal commas.
    let value_of = |s: &str| {
        if delimiter == b';' {
            s.replace(',', ".").parse::<f64>()
        } else {
            s.parse::<f64>()
        }
    };
    let numeric = |s: &str| value_of(s).is_ok();
    let has_header = head
        .iter()
        .any(|f| !numeric(f) && !["nan", "inf", "-inf"].contains(&f.to_ascii_lowercase().as_str()));
    let names = has_header.then(|| head.clone());
    if let Some(names) = &names {
        if let Some((i, j)) = same_names(names) {
            return Err(RecordError::Format {
                path: p(),
                message: format!(
                    "columns {} (`{}`) and {} (`{}`) have the same name: name each column once",
                    i + 1,
                    crate::error::echo(&names[i]),
                    j + 1,
                    crate::error::echo(&names[j])
                ),
            });
        }
    }
    let width = head.len();
    // One allocation per column of the right size: growing by doubling would hold up to twice
    // the record. (Built one by one: a cloned Vec does not keep its capacity.)
    let mut columns: Vec<Vec<f64>> = (0..width)
        .map(|_| Vec::with_capacity(layout.lines))
        .collect();
    let mut row_lines: Vec<(usize, usize)> = Vec::new();
    let mut values = 0usize;
    let name_of = |i: usize| {
        names
            .as_ref()
            .map_or(format!("{}", i + 1), |n| n[i].clone())
    };
    let mut push = |row_number: usize, fields: Vec<String>| -> Result<(), RecordError> {
        if row_lines
            .last()
            .is_none_or(|&(k, line)| line + (values - k) != row_number)
        {
            row_lines.push((values, row_number));
        }
        values += 1;
        if fields.len() != width {
            return Err(RecordError::Format {
                path: p(),
                message: format!(
                    "row {row_number} has {} fields, the first row {width}",
                    fields.len()
                ),
            });
        }
        for (i, f) in fields.iter().enumerate() {
            match value_of(f) {
                Ok(v) if v.is_finite() => columns[i].push(v),
                _ => {
                    return Err(RecordError::NotFinite {
                        path: p(),
                        row: row_number,
                        column: name_of(i),
                        value: f.clone(),
                    })
                }
            }
        }
        Ok(())
    };
    if !has_header {
        push(head_line, head)?;
    }
    for row in rows {
        let (line, row) = row.map_err(|e| RecordError::Format {
            path: p(),
            message: e.to_string(),
        })?;
        push(line, fields_of(&row))?;
    }
    if columns.first().is_none_or(|c| c.is_empty()) {
        return Err(RecordError::Format {
            path: p(),
            message: "the file holds no data rows".into(),
        });
    }
    Ok(Table {
        names,
        columns,
        row_lines,
    })
}

fn parse_mat(path: &Path, bytes: &[u8]) -> Result<Table, RecordError> {
    let p = || path.display().to_string();
    let mat = matfile::MatFile::parse(bytes).map_err(|e| RecordError::Format {
        path: p(),
        message: mat_parse_message(bytes, &e),
    })?;
    let array_names: Vec<String> = mat.arrays().iter().map(|a| a.name().to_string()).collect();
    if let Some((i, j)) = same_names(&array_names) {
        return Err(RecordError::Format {
            path: p(),
            message: if array_names[i] == array_names[j] {
                format!(
                    "two arrays are named `{}`: name each array once",
                    crate::error::echo(&array_names[i])
                )
            } else {
                format!(
                    "arrays `{}` and `{}` name the same column (names are read without case): \
                     rename one",
                    crate::error::echo(&array_names[i]),
                    crate::error::echo(&array_names[j])
                )
            },
        });
    }
    let mut names = Vec::new();
    let mut columns = Vec::new();
    for array in mat.arrays() {
        let complex = || RecordError::Format {
            path: p(),
            message: format!(
                "array `{}` is complex: a displacement record takes real values; save its real \
                 part (or its magnitude) instead",
                crate::error::echo(array.name())
            ),
        };
        let values: Vec<f64> = match array.data() {
            matfile::NumericData::Double { imag: Some(_), .. }
            | matfile::NumericData::Single { imag: Some(_), .. }
            | matfile::NumericData::Int16 { imag: Some(_), .. }
            | matfile::NumericData::Int32 { imag: Some(_), .. } => return Err(complex()),
            matfile::NumericData::Double { real, .. } => real.clone(),
            matfile::NumericData::Single { real, .. } => real.iter().map(|&v| v as f64).collect(),
            matfile::NumericData::Int16 { real, .. } => real.iter().map(|&v| v as f64).collect(),
            matfile::NumericData::Int32 { real, .. } => real.iter().map(|&v| v as f64).collect(),
            _ => continue,
        };
        let size = array.size();
        let cells = size.iter().try_fold(1usize, |n, &d| n.checked_mul(d));
        if cells != Some(values.len()) {
            return Err(RecordError::Format {
                path: p(),
                message: format!(
                    "array `{}`: its dimensions {} do not match its {} values (a damaged file?)",
                    crate::error::echo(array.name()),
                    crate::error::echo(
                        &size
                            .iter()
                            .map(usize::to_string)
                            .collect::<Vec<_>>()
                            .join("×")
                    ),
                    values.len()
                ),
            });
        }
        if size.len() == 2 && size[0] > 1 && size[1] > 1 {
            // A matrix: each column a signal, named NAME_1, NAME_2, ...
            for c in 0..size[1] {
                names.push(format!("{}_{}", array.name(), c + 1));
                columns.push(values[c * size[0]..(c + 1) * size[0]].to_vec());
            }
        } else {
            names.push(array.name().to_string());
            columns.push(values);
        }
    }
    if columns.is_empty() {
        return Err(RecordError::Format {
            path: p(),
            message: "no numeric arrays in the file".into(),
        });
    }
    // A matrix's columns are named NAME_1, NAME_2, …: one of them may be another array's name.
    if let Some((i, j)) = same_names(&names) {
        return Err(RecordError::Format {
            path: p(),
            message: format!(
                "`{}` and `{}` name the same column (a matrix's column c is read as NAME_c, and \
                 names are read without case): rename one array",
                crate::error::echo(&names[i]),
                crate::error::echo(&names[j])
            ),
        });
    }
    for (name, column) in names.iter().zip(&columns) {
        if let Some(row) = column.iter().position(|v| !v.is_finite()) {
            return Err(RecordError::NotFinite {
                path: p(),
                row: row + 1,
                column: name.clone(),
                value: column[row].to_string(),
            });
        }
    }
    Ok(Table {
        names: Some(names),
        columns,
        row_lines: vec![(0, 1)],
    })
}

/// The first two names that are one column's (equal once [`normalized`]), as (first, second)
/// positions; blank names (unnamed columns) are never looked up and may repeat.
fn same_names(names: &[String]) -> Option<(usize, usize)> {
    let n: Vec<String> = names.iter().map(|s| normalized(s)).collect();
    (1..n.len()).find_map(|j| {
        (!n[j].is_empty())
            .then(|| n[..j].iter().position(|c| *c == n[j]))
            .flatten()
            .map(|i| (i, j))
    })
}

/// Why `bytes` did not parse as MATLAB v5, in words: from the header where it tells (too short,
/// another format or version), else from the reader's error.
fn mat_parse_message(bytes: &[u8], e: &matfile::Error) -> String {
    const HEADER: usize = 128;
    if bytes.len() < HEADER {
        return format!(
            "not a MATLAB v5 file: {} bytes, shorter than the format's {HEADER}-byte header",
            bytes.len()
        );
    }
    if bytes[..4].contains(&0) {
        return "not a MATLAB v5 file: it does not start with a text header (a MATLAB v4 file? \
                save it with save(..., '-v7'))"
            .into();
    }
    let version = match &bytes[126..128] {
        b"IM" => u16::from_le_bytes([bytes[124], bytes[125]]),
        b"MI" => u16::from_be_bytes([bytes[124], bytes[125]]),
        _ => {
            return "not a MATLAB v5 file: its header has no byte-order mark (IM or MI at bytes \
                    127-128)"
                .into()
        }
    };
    match version {
        0x0100 => {}
        0x0200 => {
            return "a MATLAB v7.3 (HDF5) file, which is not read: save it with save(..., '-v7')"
                .into()
        }
        v => return format!("not a MATLAB v5 file: header version {v:#06x}, not 0x0100"),
    }
    match e {
        matfile::Error::ParseError(p) if p.is_incomplete() => {
            "a MATLAB v5 file that ends inside a data element (truncated?)".into()
        }
        matfile::Error::ParseError(_) => "a MATLAB v5 file with a damaged data element (its tag, \
             type, flags, dimensions or name do not parse)"
            .into(),
        matfile::Error::ConversionError => "a MATLAB v5 file with an array whose stored number \
             type does not convert to its class"
            .into(),
        matfile::Error::IOError(io) => format!("a MATLAB v5 file that cannot be read: {io}"),
        matfile::Error::InternalError => {
            "a MATLAB v5 file whose arrays the reader cannot take (an unsupported storage)".into()
        }
    }
}

const TIME_NAMES: [&str; 6] = ["t", "t_s", "time", "time_s", "t_ms", "time_ms"];

fn normalized(name: &str) -> String {
    name.trim()
        .to_ascii_lowercase()
        .replace(['(', ')', '[', ']', ' '], "_")
        .trim_end_matches('_')
        .replace("__", "_")
}

/// Load a record. `flags` override its sidecar; units come from the column name, else `unit`.
/// Delimited text is read in two streaming passes, so that the file's text is never held
/// whole beside its columns.
pub fn load(path: &Path, flags: &Sidecar) -> Result<MeasuredRecord, RecordError> {
    let meta = Sidecar::for_record(path)?
        .unwrap_or_default()
        .overridden_by(flags);
    if is_mat(path) {
        let bytes = std::fs::read(path).map_err(|e| RecordError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        return parse(path, &bytes, &meta);
    }
    let layout = TextLayout::of_file(path)?;
    let file = std::fs::File::open(path).map_err(|e| RecordError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let table = parse_delimited(path, std::io::BufReader::new(file), &layout)?;
    record_of(path, table, &meta)
}

fn is_mat(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mat"))
}

/// Read a record's `bytes` with its metadata, `path` naming it (its extension `.mat` selects
/// MATLAB v5, anything else delimited text) without being read.
pub fn parse(path: &Path, bytes: &[u8], meta: &Sidecar) -> Result<MeasuredRecord, RecordError> {
    let table = if is_mat(path) {
        parse_mat(path, bytes)?
    } else {
        let text = std::str::from_utf8(bytes).map_err(|e| RecordError::Format {
            path: path.display().to_string(),
            message: format!("not UTF-8 text: {e}"),
        })?;
        parse_delimited(path, text.as_bytes(), &TextLayout::of_text(text))?
    };
    record_of(path, table, meta)
}

/// The record of a parsed table: its time, displacement columns and unit.
fn record_of(path: &Path, table: Table, meta: &Sidecar) -> Result<MeasuredRecord, RecordError> {
    let p = || path.display().to_string();
    let meta = meta.clone();
    let flag_unit = meta.unit.as_deref().map(RecordUnit::parse).transpose()?;
    let wanted = meta.column.clone().unwrap_or_else(|| "y".into());
    let axis = if is_horizontal(meta.column.as_deref()) {
        Axis::X
    } else {
        Axis::Y
    };
    // The columns move out of the table (no copies: a long record is large).
    let mut table = table;
    let names = table.names.take();
    // The analysed column, the x column paired with a vertical one, the unit, and the two
    // columns' names.
    let (t, analysed, paired, unit, names_of, shaft) = match &names {
        Some(names) => {
            let n: Vec<String> = names.iter().map(|s| normalized(s)).collect();
            // The column of that name; else the one that is it with a unit (`y` finds `y_um`);
            // else one whose name begins with it and ends with a unit (`y_probe_um`). Two of
            // the same kind are ambiguous.
            let find = |want: &str| -> Result<Option<usize>, RecordError> {
                let want = normalized(want);
                if let Some(i) = n.iter().position(|c| *c == want) {
                    return Ok(Some(i));
                }
                let with_unit = |i: &usize| {
                    n[*i].strip_prefix(&want).is_some_and(|rest| {
                        rest.strip_prefix('_')
                            .is_some_and(|u| UNIT_SUFFIXES.contains(&u))
                    })
                };
                let prefixed = |i: &usize| {
                    n[*i].strip_prefix(&want).is_some_and(|rest| {
                        rest.starts_with('_') && RecordUnit::from_name(&n[*i]).is_some()
                    })
                };
                for kind in [&with_unit as &dyn Fn(&usize) -> bool, &prefixed] {
                    let found: Vec<usize> = (0..n.len()).filter(kind).collect();
                    match found[..] {
                        [] => continue,
                        [i] => return Ok(Some(i)),
                        [i, j, ..] => {
                            return Err(RecordError::Format {
                                path: p(),
                                message: format!(
                                    "column `{}` could be `{}` or `{}`: give its whole name",
                                    crate::error::echo(&want),
                                    crate::error::echo(&names[i]),
                                    crate::error::echo(&names[j])
                                ),
                            })
                        }
                    }
                }
                Ok(None)
            };
            let yi = find(&wanted)?.ok_or_else(|| RecordError::MissingColumn {
                path: p(),
                column: wanted.clone(),
                available: crate::error::echo(&names.join(", ")),
            })?;
            let y_name = &n[yi];
            // x pairs with y: the same name with its leading "y" ("fby") replaced by "x" ("fbx").
            let xi = ["y", "fby"].iter().find_map(|lead| {
                let rest = y_name.strip_prefix(lead)?;
                let x = format!("{}x{rest}", &lead[..lead.len() - 1]);
                n.iter().position(|c| *c == x)
            });
            let times: Vec<usize> = (0..n.len())
                .filter(|&i| TIME_NAMES.contains(&n[i].as_str()))
                .collect();
            if let [i, j, ..] = times[..] {
                return Err(RecordError::Format {
                    path: p(),
                    message: format!(
                        "two time columns, `{}` and `{}`: keep one",
                        crate::error::echo(&names[i]),
                        crate::error::echo(&names[j])
                    ),
                });
            }
            let ti = times.first().copied();
            if ti == Some(yi) {
                return Err(RecordError::Format {
                    path: p(),
                    message: format!("`{}` is the time column, not a signal", names[yi]),
                });
            }
            // (A MATLAB array may be empty, 0×0.)
            if let Some(i) = [ti, Some(yi), xi]
                .into_iter()
                .flatten()
                .find(|&i| table.columns[i].is_empty())
            {
                return Err(RecordError::TooShort {
                    path: p(),
                    message: format!(
                        "column `{}` is empty: it holds no samples",
                        crate::error::echo(&names[i])
                    ),
                });
            }
            let named = RecordUnit::from_name(&names[yi]);
            if let (Some(named), Some(flag)) = (named, flag_unit) {
                if named != flag {
                    return Err(RecordError::Format {
                        path: p(),
                        message: format!(
                            "column `{}` carries its unit in its name, and unit = {} says \
                             otherwise: give one of them",
                            crate::error::echo(&names[yi]),
                            crate::error::echo(meta.unit.as_deref().unwrap_or_default())
                        ),
                    });
                }
            }
            let unit = named.or(flag_unit);
            // The shaft's angle or a tacho, for order tracking.
            let free = |i: &usize| Some(*i) != ti && *i != yi && Some(*i) != xi;
            let angle_i = (0..n.len())
                .filter(free)
                .find(|&i| n[i] == "shaft_angle_rad");
            let tacho_i = (0..n.len())
                .filter(free)
                .find(|&i| n[i].starts_with("tacho") || n[i].starts_with("keyphasor"));
            let shaft = (
                angle_i.map(|i| std::mem::take(&mut table.columns[i])),
                tacho_i.map(|i| std::mem::take(&mut table.columns[i])),
            );
            let time = ti.map(|i| {
                let scale = if n[i].ends_with("ms") { 1e-3 } else { 1.0 };
                let mut t = std::mem::take(&mut table.columns[i]);
                t.iter_mut().for_each(|v| *v *= scale);
                t
            });
            (
                time,
                std::mem::take(&mut table.columns[yi]),
                xi.map(|i| std::mem::take(&mut table.columns[i])),
                unit,
                (
                    names[yi].clone(),
                    xi.map_or_else(String::new, |i| names[i].clone()),
                ),
                shaft,
            )
        }
        None => {
            // Without a header: y [x] with a given sample rate, else t y [x].
            let c = &mut table.columns;
            let offset = usize::from(meta.sample_rate_hz.is_none());
            if c.len() <= offset {
                return Err(RecordError::NeedsSetting {
                    path: p(),
                    message: format!(
                        "column `y` not found in {} unnamed column(s): give a header (t_s, y_um, \
                         x_um) or a sample rate (sample_rate_hz) for a record without a time column",
                        c.len()
                    ),
                    setting: Setting::SampleRate,
                });
            }
            if axis == Axis::X && c.len() > offset + 1 {
                return Err(RecordError::Format {
                    path: p(),
                    message: format!(
                        "`column = {}` takes the record's one signal column as horizontal, \
                         but this record without a header has {} (t y x): give a header naming \
                         the columns",
                        crate::error::echo(&wanted),
                        c.len() - offset
                    ),
                });
            }
            let time = (offset == 1).then(|| std::mem::take(&mut c[0]));
            let x = c.get_mut(offset + 1).map(std::mem::take);
            (
                time,
                std::mem::take(&mut c[offset]),
                x,
                flag_unit,
                (wanted.clone(), "x".to_string()),
                (None, None),
            )
        }
    };
    let (column_name, paired_name) = names_of;
    let unit = unit.ok_or_else(|| RecordError::NeedsSetting {
        path: p(),
        message: "the column's unit is unknown: name the column with its unit (y_um, y_mm, y_m, \
                  fby_n) or give the unit"
            .into(),
        setting: Setting::Unit,
    })?;
    // A given rate is checked whether or not a time column also gives one (a NaN must not be
    // passed over because it compares unequal to nothing).
    if let Some(rate) = meta.sample_rate_hz.filter(|r| !(r.is_finite() && *r > 0.0)) {
        return Err(RecordError::NeedsSetting {
            path: p(),
            message: format!(
                "sample_rate_hz = {} must be a positive finite rate in Hz",
                crate::error::number(rate)
            ),
            setting: Setting::SampleRate,
        });
    }
    let (sample_rate_hz, start_time_s) = match (&t, meta.sample_rate_hz) {
        (Some(t), rate) => {
            for i in 1..t.len() {
                if t[i] <= t[i - 1] {
                    return Err(RecordError::NonMonotonicTime {
                        path: p(),
                        row: table.line(i),
                        previous: t[i - 1],
                        next: t[i],
                    });
                }
            }
            if t.len() < 2 {
                return Err(RecordError::TooShort {
                    path: p(),
                    message: "one sample is not a record".into(),
                });
            }
            let from_time = (t.len() - 1) as f64 / (t[t.len() - 1] - t[0]);
            let dt = 1.0 / from_time;
            if let Some(i) = (1..t.len()).find(|&i| ((t[i] - t[i - 1]) - dt).abs() > 0.01 * dt) {
                return Err(RecordError::Format {
                    path: p(),
                    message: format!(
                        "the time column is not evenly spaced at row {} ({} s step against {} s)",
                        table.line(i),
                        crate::error::number(t[i] - t[i - 1]),
                        crate::error::number(dt)
                    ),
                });
            }
            if t.len() != analysed.len() {
                return Err(RecordError::Format {
                    path: p(),
                    message: format!(
                        "the time column has {} samples and {axis} {}",
                        t.len(),
                        analysed.len()
                    ),
                });
            }
            if let Some(rate) = rate.filter(|r| (r / from_time - 1.0).abs() > 1e-3) {
                return Err(RecordError::Format {
                    path: p(),
                    message: format!(
                        "the time column gives {} Hz but the sample rate is set to {} Hz: drop one",
                        crate::error::number(from_time),
                        crate::error::number(rate)
                    ),
                });
            }
            (from_time, t[0])
        }
        (None, Some(rate)) => (rate, 0.0),
        (None, None) => {
            return Err(RecordError::NeedsSetting {
                path: p(),
                message: "no time column and no sample rate: give sample_rate_hz or a t_s column"
                    .into(),
                setting: Setting::SampleRate,
            })
        }
    };
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(RecordError::Format {
            path: p(),
            message: format!("sample rate {sample_rate_hz} Hz must be positive"),
        });
    }
    let si = unit.to_si();
    let quantity = unit.quantity();
    // A force's axis comes from its name: fbx/x horizontal, fby/y vertical. Any other (the pull
    // fux, fuy, say, or fx) is not known to be the force on the bearing, nor on which axis.
    let known_axis = ["fbx", "fby", "x", "y"]
        .iter()
        .any(|lead| normalized(&column_name).starts_with(lead));
    if quantity == Quantity::Force && !known_axis {
        return Err(RecordError::Format {
            path: p(),
            message: format!(
                "column `{}` is a force, and its name does not say which: name the force on \
                 the bearing fbx… (horizontal) or fby… (vertical), as response.csv does",
                crate::error::echo(&column_name)
            ),
        });
    }
    let analysed: Vec<f64> = analysed.iter().map(|v| v * si).collect();
    let paired: Option<Vec<f64>> = paired.map(|x| x.iter().map(|v| v * si).collect());
    check_signal(path, &column_name, &analysed, quantity)?;
    if let Some(x) = &paired {
        if x.len() != analysed.len() {
            return Err(RecordError::Format {
                path: p(),
                message: format!(
                    "x has {} samples and y {}: the columns must be equally long",
                    x.len(),
                    analysed.len()
                ),
            });
        }
        check_signal(path, &paired_name, x, quantity)?;
    }
    // Only a vertical column has an x paired with it (a horizontal one is x itself).
    let (x, y) = match axis {
        Axis::X => (Some(analysed), None),
        Axis::Y => (paired, Some(analysed)),
    };
    Ok(MeasuredRecord {
        path: path.to_path_buf(),
        sample_rate_hz,
        start_time_s,
        x,
        y,
        quantity,
        column_name,
        meta,
        shaft_angle_rad: shaft.0,
        tacho: shaft.1,
    })
}

/// A signal must vary, and stay below a metre for a displacement or a meganewton for a force
/// (anything larger is a unit error).
fn check_signal(path: &Path, name: &str, v: &[f64], quantity: Quantity) -> Result<(), RecordError> {
    let p = || path.display().to_string();
    let (limit, unit, what) = match quantity {
        Quantity::Displacement => (1.0, "m", "a shaft displacement"),
        Quantity::Force => (1e6, "N", "a bearing force"),
    };
    let name = crate::error::echo(name);
    if let Some(i) = v.iter().position(|a| a.abs() >= limit) {
        return Err(RecordError::Format {
            path: p(),
            message: format!(
                "column `{name}` = {:.3e} {unit} at sample {}: not {what}, which stays below \
                 {limit:e} {unit}; check the unit",
                v[i],
                i + 1
            ),
        });
    }
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &a| {
            (lo.min(a), hi.max(a))
        });
    let varies = hi - lo > 1e-15; // false for NaN too
    if !varies {
        return Err(RecordError::Format {
            path: p(),
            message: format!(
                "column `{name}` does not vary (range {:.3e} {unit}): there is no vibration to \
                 analyse",
                hi - lo
            ),
        });
    }
    Ok(())
}

/// The quantisation step of a signal: the smallest gap between its distinct values, when the
/// values sit on a grid (few distinct values); `None` for continuous data.
pub(crate) fn quantization_step(signal: &[f64]) -> Option<f64> {
    let mut v: Vec<f64> = signal.to_vec();
    v.sort_by(f64::total_cmp);
    v.dedup();
    if v.len() < 2 || v.len() * 4 > signal.len() {
        return None;
    }
    let span = v[v.len() - 1] - v[0];
    v.windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 1e-9 * span)
        .reduce(f64::min)
}
