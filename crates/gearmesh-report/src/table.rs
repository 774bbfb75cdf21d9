//! Result tables written as CSV or Parquet from one definition.
//!
//! A table is a column set ([`Columns`]) and a way to turn one item (a position, a sample) into
//! rows ([`Rows`]). Rows are buffered column by column in a [`Chunk`] of [`CHUNK_ROWS`] rows and
//! handed to a [`ChunkWriter`]: [`CsvChunks`] formats the rows of a chunk in parallel pieces
//! (shortest round-trip floats by `ryu`) and writes them in order, [`ParquetChunks`] turns the
//! chunk into an Arrow record batch. So a new column (the tooth numbers of a contact, say) is one
//! line in the table's definition, and both formats, the header and the Parquet schema follow.
//!
//! Both writers take any `io::Write`, so each format is tested with a `Vec<u8>`.

use std::io::{self, Write};
use std::sync::Arc;

use rayon::prelude::*;

/// Rows buffered before a chunk is formatted and written.
pub const CHUNK_ROWS: usize = 16_384;
/// Rows per Parquet row group (bounds the memory the writer holds).
pub const PARQUET_ROW_GROUP: usize = 131_072;
/// Rows one thread formats at a time when a CSV chunk is written in parallel.
const CSV_PIECE_ROWS: usize = 2_048;

/// The type of a column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A float; blank in CSV (null in Parquet) when missing.
    Float,
    /// A signed integer.
    Int,
    /// Text.
    Text,
}

/// A named, typed column. The name carries the unit (`lste_um`), as in every output file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Column {
    /// Column name with its unit.
    pub name: String,
    /// Its type.
    pub kind: Kind,
}

impl Column {
    /// A float column.
    pub fn float(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            kind: Kind::Float,
        }
    }

    /// An integer column.
    pub fn int(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            kind: Kind::Int,
        }
    }

    /// A text column.
    pub fn text(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            kind: Kind::Text,
        }
    }
}

/// The column set of a table.
pub trait Columns {
    /// The columns, in file order.
    fn columns(&self) -> Vec<Column>;
}

/// How one item of type `T` becomes rows of the table.
pub trait Rows<T: ?Sized>: Columns {
    /// Appends the rows of `item` to `chunk` (each row fills every column once, in order).
    fn rows(&self, item: &T, chunk: &mut Chunk);
}

/// The values of one column of a chunk.
#[derive(Debug, Clone, PartialEq)]
pub enum Values {
    /// Floats and whether each is present.
    Float(Vec<f64>, Vec<bool>),
    /// Integers.
    Int(Vec<i64>),
    /// Text.
    Text(Vec<String>),
}

impl Values {
    fn len(&self) -> usize {
        match self {
            Self::Float(v, _) => v.len(),
            Self::Int(v) => v.len(),
            Self::Text(v) => v.len(),
        }
    }

    fn clear(&mut self) {
        match self {
            Self::Float(v, ok) => {
                v.clear();
                ok.clear();
            }
            Self::Int(v) => v.clear(),
            Self::Text(v) => v.clear(),
        }
    }
}

/// Rows buffered column by column.
#[derive(Debug, Clone, PartialEq)]
pub struct Chunk {
    /// One entry per column.
    pub values: Vec<Values>,
    rows: usize,
}

impl Chunk {
    /// An empty chunk for `columns`.
    pub fn new(columns: &[Column]) -> Self {
        let values = columns
            .iter()
            .map(|c| match c.kind {
                Kind::Float => Values::Float(Vec::new(), Vec::new()),
                Kind::Int => Values::Int(Vec::new()),
                Kind::Text => Values::Text(Vec::new()),
            })
            .collect();
        Self { values, rows: 0 }
    }

    /// Starts a row; fill it with the [`Row`] methods, one call per column in order.
    pub fn row(&mut self) -> Row<'_> {
        self.rows += 1;
        Row {
            chunk: self,
            col: 0,
        }
    }

    /// Rows in the chunk.
    pub fn len(&self) -> usize {
        self.rows
    }

    /// True when the chunk holds no row.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// Empties the chunk, keeping its allocations.
    pub fn clear(&mut self) {
        self.values.iter_mut().for_each(Values::clear);
        self.rows = 0;
    }

    /// Every column holds one value per row (a table definition that filled a row wrongly is a
    /// bug, reported as an error rather than a corrupt file).
    fn check(&self) -> io::Result<()> {
        match self.values.iter().position(|v| v.len() != self.rows) {
            None => Ok(()),
            Some(c) => Err(io::Error::other(format!(
                "internal error: column {} has {} values for {} rows",
                c + 1,
                self.values[c].len(),
                self.rows
            ))),
        }
    }
}

/// Fills one row of a [`Chunk`], column by column.
pub struct Row<'a> {
    chunk: &'a mut Chunk,
    col: usize,
}

impl Row<'_> {
    fn next(&mut self) -> Option<&mut Values> {
        let c = self.col;
        self.col += 1;
        self.chunk.values.get_mut(c)
    }

    /// A float (a non-finite value is written as missing: outputs never hold NaN or inf).
    pub fn float(&mut self, v: f64) -> &mut Self {
        self.opt(Some(v))
    }

    /// A float that may be missing.
    pub fn opt(&mut self, v: Option<f64>) -> &mut Self {
        let v = v.filter(|x| x.is_finite());
        match self.next() {
            Some(Values::Float(vals, ok)) => {
                vals.push(v.unwrap_or(0.0));
                ok.push(v.is_some());
            }
            Some(Values::Int(vals)) => vals.push(v.unwrap_or(0.0) as i64),
            Some(Values::Text(vals)) => vals.push(v.map(format_float).unwrap_or_default()),
            None => {}
        }
        self
    }

    /// An integer.
    pub fn int(&mut self, v: i64) -> &mut Self {
        match self.next() {
            Some(Values::Int(vals)) => vals.push(v),
            Some(Values::Float(vals, ok)) => {
                vals.push(v as f64);
                ok.push(true);
            }
            Some(Values::Text(vals)) => vals.push(v.to_string()),
            None => {}
        }
        self
    }

    /// Text.
    pub fn text(&mut self, v: &str) -> &mut Self {
        match self.next() {
            Some(Values::Text(vals)) => vals.push(v.to_string()),
            Some(Values::Float(vals, ok)) => {
                let x = v.parse::<f64>().ok().filter(|x| x.is_finite());
                vals.push(x.unwrap_or(0.0));
                ok.push(x.is_some());
            }
            Some(Values::Int(vals)) => vals.push(v.parse().unwrap_or(0)),
            None => {}
        }
        self
    }
}

/// The output formats of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TableFormat {
    /// Comma-separated text with a header row.
    Csv,
    /// Apache Parquet (Snappy-compressed), the CSV's columns with types.
    Parquet,
}

impl TableFormat {
    /// The file extension (`csv`, `parquet`).
    pub fn extension(self) -> &'static str {
        match self {
            Self::Csv => "csv",
            Self::Parquet => "parquet",
        }
    }
}

/// Writes chunks of a table to some output.
pub trait ChunkWriter {
    /// Writes the rows of `chunk`.
    fn write(&mut self, chunk: &Chunk) -> io::Result<()>;
    /// Writes what is buffered and the file's footer, and flushes.
    fn finish(self: Box<Self>) -> io::Result<()>;
}

/// Appends `v` in its shortest round-trip form (`ryu`), without a trailing `.0`; zero as `0`.
pub fn push_float(buf: &mut Vec<u8>, v: f64, ryu: &mut ryu::Buffer) {
    if !v.is_finite() {
        return;
    }
    if v == 0.0 {
        buf.push(b'0');
        return;
    }
    let s = ryu.format_finite(v);
    let s = s.strip_suffix(".0").unwrap_or(s);
    buf.extend_from_slice(s.as_bytes());
}

/// `v` in the form [`push_float`] writes.
pub fn format_float(v: f64) -> String {
    let mut buf = Vec::new();
    push_float(&mut buf, v, &mut ryu::Buffer::new());
    String::from_utf8(buf).unwrap_or_default()
}

/// Appends a CSV field, quoted only when it must be (RFC 4180).
fn push_text(buf: &mut Vec<u8>, s: &str) {
    if s.bytes().any(|b| matches!(b, b',' | b'"' | b'\n' | b'\r')) {
        buf.push(b'"');
        for b in s.bytes() {
            if b == b'"' {
                buf.push(b'"');
            }
            buf.push(b);
        }
        buf.push(b'"');
    } else {
        buf.extend_from_slice(s.as_bytes());
    }
}

/// CSV output: header row, then each chunk formatted in parallel pieces written in order.
pub struct CsvChunks<W: Write> {
    w: W,
}

impl<W: Write> CsvChunks<W> {
    /// Writes the header of `columns`.
    pub fn new(mut w: W, columns: &[Column]) -> io::Result<Self> {
        let mut line = Vec::new();
        for (i, c) in columns.iter().enumerate() {
            if i > 0 {
                line.push(b',');
            }
            push_text(&mut line, &c.name);
        }
        line.push(b'\n');
        w.write_all(&line)?;
        Ok(Self { w })
    }
}

fn format_rows(chunk: &Chunk, rows: std::ops::Range<usize>) -> Vec<u8> {
    let mut buf = Vec::with_capacity(rows.len() * 16 * chunk.values.len());
    let mut ryu = ryu::Buffer::new();
    let mut itoa = itoa::Buffer::new();
    for r in rows {
        for (c, col) in chunk.values.iter().enumerate() {
            if c > 0 {
                buf.push(b',');
            }
            match col {
                Values::Float(v, ok) => {
                    if ok[r] {
                        push_float(&mut buf, v[r], &mut ryu);
                    }
                }
                Values::Int(v) => buf.extend_from_slice(itoa.format(v[r]).as_bytes()),
                Values::Text(v) => push_text(&mut buf, &v[r]),
            }
        }
        buf.push(b'\n');
    }
    buf
}

impl<W: Write> ChunkWriter for CsvChunks<W> {
    fn write(&mut self, chunk: &Chunk) -> io::Result<()> {
        chunk.check()?;
        let n = chunk.len();
        let pieces: Vec<Vec<u8>> = (0..n.div_ceil(CSV_PIECE_ROWS))
            .into_par_iter()
            .map(|p| format_rows(chunk, p * CSV_PIECE_ROWS..((p + 1) * CSV_PIECE_ROWS).min(n)))
            .collect();
        for p in pieces {
            self.w.write_all(&p)?;
        }
        Ok(())
    }

    fn finish(mut self: Box<Self>) -> io::Result<()> {
        self.w.flush()
    }
}

/// The Arrow schema of `columns` (floats nullable: a blank CSV cell is a null).
pub fn arrow_schema(columns: &[Column]) -> arrow_schema::SchemaRef {
    use arrow_schema::{DataType, Field, Schema};
    let fields: Vec<Field> = columns
        .iter()
        .map(|c| match c.kind {
            Kind::Float => Field::new(&c.name, DataType::Float64, true),
            Kind::Int => Field::new(&c.name, DataType::Int64, false),
            Kind::Text => Field::new(&c.name, DataType::Utf8, false),
        })
        .collect();
    let meta = [(
        "gearmesh_version".to_string(),
        env!("CARGO_PKG_VERSION").to_string(),
    )]
    .into_iter()
    .collect();
    Arc::new(Schema::new_with_metadata(fields, meta))
}

/// Parquet output (Snappy), one record batch per chunk, through the Arrow writer.
pub struct ParquetChunks<W: Write + Send> {
    w: parquet::arrow::ArrowWriter<W>,
    schema: arrow_schema::SchemaRef,
}

fn parquet_error(e: impl std::fmt::Display) -> io::Error {
    io::Error::other(format!("writing Parquet: {e}"))
}

impl<W: Write + Send> ParquetChunks<W> {
    /// Starts a Parquet file of `columns`.
    pub fn new(w: W, columns: &[Column]) -> io::Result<Self> {
        let schema = arrow_schema(columns);
        // Measured floats rarely repeat: dictionary encoding only costs time. Row groups of
        // PARQUET_ROW_GROUP rows keep the writer's buffer bounded on long sweeps.
        let props = parquet::file::properties::WriterProperties::builder()
            .set_compression(parquet::basic::Compression::SNAPPY)
            .set_dictionary_enabled(false)
            .set_max_row_group_row_count(Some(PARQUET_ROW_GROUP))
            .set_created_by(format!("gearmesh {}", env!("CARGO_PKG_VERSION")))
            .build();
        let w = parquet::arrow::ArrowWriter::try_new(w, schema.clone(), Some(props))
            .map_err(parquet_error)?;
        Ok(Self { w, schema })
    }
}

impl<W: Write + Send> ChunkWriter for ParquetChunks<W> {
    fn write(&mut self, chunk: &Chunk) -> io::Result<()> {
        use arrow_array::{ArrayRef, Float64Array, Int64Array, StringArray};
        chunk.check()?;
        if chunk.is_empty() {
            return Ok(());
        }
        let arrays: Vec<ArrayRef> = chunk
            .values
            .iter()
            .map(|v| -> ArrayRef {
                match v {
                    Values::Float(x, ok) if ok.iter().all(|&b| b) => {
                        Arc::new(Float64Array::from(x.clone()))
                    }
                    Values::Float(x, ok) => Arc::new(Float64Array::from_iter(
                        x.iter().zip(ok).map(|(&x, &ok)| ok.then_some(x)),
                    )),
                    Values::Int(x) => Arc::new(Int64Array::from(x.clone())),
                    Values::Text(x) => Arc::new(StringArray::from_iter_values(x)),
                }
            })
            .collect();
        let batch = arrow_array::RecordBatch::try_new(self.schema.clone(), arrays)
            .map_err(parquet_error)?;
        self.w.write(&batch).map_err(parquet_error)
    }

    fn finish(self: Box<Self>) -> io::Result<()> {
        let mut inner = self.w.into_inner().map_err(parquet_error)?;
        inner.flush()
    }
}

/// A table being written: items go in, chunks of rows go out in the chosen format.
pub struct TableStream<'a, D> {
    def: D,
    chunk: Chunk,
    out: Box<dyn ChunkWriter + 'a>,
}

impl<'a, D: Columns> TableStream<'a, D> {
    /// Starts the table `def` in `format` on `w` (the CSV header is written now).
    pub fn new<W: Write + Send + 'a>(w: W, format: TableFormat, def: D) -> io::Result<Self> {
        let columns = def.columns();
        let out: Box<dyn ChunkWriter + 'a> = match format {
            TableFormat::Csv => Box::new(CsvChunks::new(w, &columns)?),
            TableFormat::Parquet => Box::new(ParquetChunks::new(w, &columns)?),
        };
        Ok(Self {
            def,
            chunk: Chunk::new(&columns),
            out,
        })
    }

    /// Adds the rows of one item.
    pub fn push<T: ?Sized>(&mut self, item: &T) -> io::Result<()>
    where
        D: Rows<T>,
    {
        self.def.rows(item, &mut self.chunk);
        if self.chunk.len() >= CHUNK_ROWS {
            self.out.write(&self.chunk)?;
            self.chunk.clear();
        }
        Ok(())
    }

    /// Writes the remaining rows and closes the file.
    pub fn finish(mut self) -> io::Result<()> {
        if !self.chunk.is_empty() {
            self.out.write(&self.chunk)?;
        }
        self.out.finish()
    }
}

/// Writes every item of `items` as one table to `w` (for small tables held in memory).
pub fn write_all<'i, T: 'i + ?Sized, D: Rows<T>, W: Write + Send>(
    w: W,
    format: TableFormat,
    def: D,
    items: impl IntoIterator<Item = &'i T>,
) -> io::Result<()> {
    let mut t = TableStream::new(w, format, def)?;
    for item in items {
        t.push(item)?;
    }
    t.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Squares;

    impl Columns for Squares {
        fn columns(&self) -> Vec<Column> {
            vec![
                Column::int("n"),
                Column::float("square_m2"),
                Column::float("inverse_per_m"),
                Column::text("label"),
            ]
        }
    }

    impl Rows<i64> for Squares {
        fn rows(&self, n: &i64, chunk: &mut Chunk) {
            chunk
                .row()
                .int(*n)
                .float((*n * *n) as f64 * 0.5)
                .opt((*n != 0).then(|| 1.0 / *n as f64))
                .text(if *n % 2 == 0 { "even, \"x\"" } else { "odd" });
        }
    }

    #[test]
    fn floats_are_shortest_round_trip() {
        for v in [
            0.1,
            1.0 / 3.0,
            6.005845788e-12,
            2.1189e8,
            -59.5,
            1e-300,
            12.0,
        ] {
            let s = format_float(v);
            assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
        }
        assert_eq!(format_float(12.0), "12");
        assert_eq!(format_float(-0.0), "0");
        assert_eq!(format_float(0.25), "0.25");
        assert_eq!(format_float(f64::NAN), "");
    }

    #[test]
    fn csv_has_header_quotes_blanks_and_every_row_across_chunks() {
        let n = CHUNK_ROWS as i64 * 2 + 5;
        let mut buf = Vec::new();
        write_all(
            &mut buf,
            TableFormat::Csv,
            Squares,
            &(0..n).collect::<Vec<_>>(),
        )
        .unwrap();
        let text = String::from_utf8(buf).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len() as i64, n + 1);
        assert_eq!(lines[0], "n,square_m2,inverse_per_m,label");
        assert_eq!(lines[1], "0,0,,\"even, \"\"x\"\"\"");
        assert_eq!(lines[4], "3,4.5,0.3333333333333333,odd");
        // Through the csv crate, every value reads back exactly.
        let mut r = csv::Reader::from_reader(text.as_bytes());
        for (i, rec) in r.records().enumerate() {
            let rec = rec.unwrap();
            let i = i as i64;
            assert_eq!(rec[0].parse::<i64>().unwrap(), i);
            assert_eq!(rec[1].parse::<f64>().unwrap(), (i * i) as f64 * 0.5);
            if i > 0 {
                assert_eq!(rec[2].parse::<f64>().unwrap(), 1.0 / i as f64);
            }
        }
    }

    #[test]
    fn parquet_reads_back_with_types_nulls_and_values() {
        use arrow_array::{Array, Float64Array, Int64Array, StringArray};
        let n = CHUNK_ROWS as i64 + 7;
        let mut buf = Vec::new();
        write_all(
            &mut buf,
            TableFormat::Parquet,
            Squares,
            &(0..n).collect::<Vec<_>>(),
        )
        .unwrap();
        let reader = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(
            bytes::Bytes::from(buf),
        )
        .unwrap()
        .build()
        .unwrap();
        let mut seen = 0i64;
        for batch in reader {
            let b = batch.unwrap();
            let names: Vec<String> = b
                .schema()
                .fields()
                .iter()
                .map(|f| f.name().clone())
                .collect();
            assert_eq!(names, ["n", "square_m2", "inverse_per_m", "label"]);
            let ns = b.column(0).as_any().downcast_ref::<Int64Array>().unwrap();
            let sq = b.column(1).as_any().downcast_ref::<Float64Array>().unwrap();
            let inv = b.column(2).as_any().downcast_ref::<Float64Array>().unwrap();
            let lab = b.column(3).as_any().downcast_ref::<StringArray>().unwrap();
            for r in 0..b.num_rows() {
                let i = seen + r as i64;
                assert_eq!(ns.value(r), i);
                assert_eq!(sq.value(r), (i * i) as f64 * 0.5);
                assert_eq!(inv.is_null(r), i == 0);
                if i > 0 {
                    assert_eq!(inv.value(r), 1.0 / i as f64);
                }
                assert_eq!(lab.value(r), if i % 2 == 0 { "even, \"x\"" } else { "odd" });
            }
            seen += b.num_rows() as i64;
        }
        assert_eq!(seen, n);
    }
}
