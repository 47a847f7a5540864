//! [`ParquetWriter`]: the recorded rows as an Apache Parquet file, for recordings too
//! large for CSV. Every column (`time`, then `inst.var` as in the CSV header) is a required
//! DOUBLE; the values are the same bits the CSV would print. Pages are BYTE_STREAM_SPLIT without
//! dictionaries, compressed with LZ4 (LZ4_RAW, which readers have had since 2021); pyarrow reads it.
//!
//! The stepping thread only copies each row into column buffers; a writer thread encodes and
//! compresses each row group of [`ROW_GROUP_ROWS`] rows and writes it.

use crate::Error;
use crate::observer::Observer;
use parquet::basic::{Compression, Encoding, Repetition, Type as Physical};
use parquet::data_type::DoubleType;
use parquet::file::properties::{EnabledStatistics, WriterProperties};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use std::io::Write;
use std::sync::Arc;
use std::sync::mpsc::{SyncSender, sync_channel};
use std::thread::JoinHandle;

/// Rows per row group (about 8 MB of doubles per group for the HAUV system's 34 recorded columns
/// of a full recording; two groups are in flight at most).
pub const ROW_GROUP_ROWS: usize = 32_768;

fn parquet_error(e: parquet::errors::ParquetError) -> Error {
    Error::Io(format!("writing the Parquet file: {e}"))
}

/// Writes the rows as a Parquet file into `out`, encoding off the stepping thread.
pub struct ParquetWriter {
    /// One buffer per column, `time` first.
    group: Vec<Vec<f64>>,
    to_writer: Option<SyncSender<Vec<Vec<f64>>>>,
    thread: Option<JoinHandle<Result<(), Error>>>,
    out: Option<Box<dyn Write + Send>>,
}

impl ParquetWriter {
    /// A writer into `out` (a file; the Parquet writer buffers its own pages). The thread starts
    /// with [`Observer::start`].
    pub fn new<W: Write + Send + 'static>(out: W) -> ParquetWriter {
        ParquetWriter {
            group: Vec::new(),
            to_writer: None,
            thread: None,
            out: Some(Box::new(out)),
        }
    }

    /// The schema: `time`, then one required DOUBLE per recorded column.
    fn schema(columns: &[String]) -> Result<Type, Error> {
        let mut fields = Vec::with_capacity(columns.len() + 1);
        for name in std::iter::once("time").chain(columns.iter().map(String::as_str)) {
            let field = Type::primitive_type_builder(name, Physical::DOUBLE)
                .with_repetition(Repetition::REQUIRED)
                .build()
                .map_err(parquet_error)?;
            fields.push(Arc::new(field));
        }
        Type::group_type_builder("cosim")
            .with_fields(fields)
            .build()
            .map_err(parquet_error)
    }

    fn properties() -> WriterProperties {
        WriterProperties::builder()
            .set_created_by(format!("cosim {}", env!("CARGO_PKG_VERSION")))
            // LZ4_RAW, not zstd: on simulated signals it compresses within a few percent of zstd
            // (docs/python.md), and it is pure Rust here (lz4_flex) where zstd is a C library
            // built for every target.
            .set_compression(Compression::LZ4_RAW)
            // No dictionaries: nearly every value of a simulated signal is distinct, and a
            // dictionary of distinct doubles is larger than the doubles. Constant columns cost
            // nothing anyway:
            // LZ4 compresses their repeated bytes to almost nothing.
            .set_dictionary_enabled(false)
            // The bytes of each double split into eight streams (signs and exponents together,
            // then the mantissa from its high bytes down), which LZ4 compresses far better than
            // plain doubles.
            .set_encoding(Encoding::BYTE_STREAM_SPLIT)
            .set_statistics_enabled(EnabledStatistics::Chunk)
            .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
            .build()
    }

    fn spawn(&mut self, columns: &[String]) -> Result<(), Error> {
        let schema = Arc::new(Self::schema(columns)?);
        let props = Arc::new(Self::properties());
        let out = self.out.take().unwrap_or_else(|| Box::new(std::io::sink()));
        let mut file = SerializedFileWriter::new(out, schema, props).map_err(parquet_error)?;
        let (tx, rx) = sync_channel::<Vec<Vec<f64>>>(1);
        self.to_writer = Some(tx);
        self.thread = Some(std::thread::spawn(move || {
            for group in rx {
                let mut rg = file.next_row_group().map_err(parquet_error)?;
                for values in &group {
                    let mut col = rg.next_column().map_err(parquet_error)?.ok_or_else(|| {
                        Error::Io("the Parquet schema has too few columns".into())
                    })?;
                    col.typed::<DoubleType>()
                        .write_batch(values, None, None)
                        .map_err(parquet_error)?;
                    col.close().map_err(parquet_error)?;
                }
                rg.close().map_err(parquet_error)?;
            }
            // An empty recording (an error before the first row) is still a valid file.
            let mut inner = file.into_inner().map_err(parquet_error)?;
            inner.flush().map_err(|source| Error::File {
                context: "writing the Parquet file".into(),
                source,
            })
        }));
        Ok(())
    }

    /// Hand the current group to the writer thread; if it stopped, its error.
    fn send(&mut self) -> Result<(), Error> {
        let width = self.group.len();
        let full = std::mem::replace(
            &mut self.group,
            (0..width)
                .map(|_| Vec::with_capacity(ROW_GROUP_ROWS))
                .collect(),
        );
        match self.to_writer.as_ref().map(|tx| tx.send(full)) {
            Some(Ok(())) => Ok(()),
            _ => self
                .join()
                .and(Err(Error::Io("the Parquet writer thread stopped".into()))),
        }
    }

    fn join(&mut self) -> Result<(), Error> {
        self.to_writer = None;
        match self.thread.take() {
            Some(t) => t
                .join()
                .unwrap_or_else(|_| Err(Error::Io("the Parquet writer thread panicked".into()))),
            None => Ok(()),
        }
    }
}

impl Observer for ParquetWriter {
    fn start(&mut self, columns: &[String]) -> Result<(), Error> {
        self.group = (0..=columns.len())
            .map(|_| Vec::with_capacity(ROW_GROUP_ROWS))
            .collect();
        self.spawn(columns)
    }
    fn row(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        if values.len() + 1 != self.group.len() {
            return Err(Error::System(format!(
                "a row of {} values for {} columns",
                values.len(),
                self.group.len().saturating_sub(1)
            )));
        }
        self.group[0].push(time);
        for (col, x) in self.group[1..].iter_mut().zip(values) {
            col.push(*x);
        }
        if self.group[0].len() >= ROW_GROUP_ROWS {
            self.send()?;
        }
        Ok(())
    }
    fn finish(&mut self) -> Result<(), Error> {
        if self.group.first().is_some_and(|c| !c.is_empty()) {
            self.send()?;
        }
        self.join()
    }
}

impl Drop for ParquetWriter {
    fn drop(&mut self) {
        // A run that ended without finish: end the thread (the file is then incomplete).
        let _ = self.join();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observer::testing::*;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;

    /// Column names, rows and the number of row groups.
    fn read_back(bytes: Vec<u8>) -> (Vec<String>, Vec<Vec<f64>>, usize) {
        let mut f = tempfile::tempfile().unwrap();
        f.write_all(&bytes).unwrap();
        let r = SerializedFileReader::new(f).unwrap();
        let names = r
            .metadata()
            .file_metadata()
            .schema_descr()
            .columns()
            .iter()
            .map(|c| c.name().to_owned())
            .collect();
        let rows = r
            .get_row_iter(None)
            .unwrap()
            .map(|row| {
                row.unwrap()
                    .get_column_iter()
                    .map(|(_, f)| match f {
                        Field::Double(x) => *x,
                        other => panic!("not a double: {other:?}"),
                    })
                    .collect()
            })
            .collect();
        (names, rows, r.metadata().num_row_groups())
    }

    #[test]
    fn every_row_reads_back_bit_for_bit_across_row_groups() {
        let columns: Vec<String> = vec!["a.x".into(), "b.\"y\"".into(), "c".into()];
        let n = 2 * ROW_GROUP_ROWS + 17;
        let rows: Vec<(f64, Vec<f64>)> = (0..n)
            .map(|k| {
                let t = k as f64 * 2e-3;
                (
                    t,
                    vec![
                        (t * 3.1).sin() / 7.0,
                        -0.0,
                        if k % 3 == 0 {
                            f64::NAN
                        } else {
                            1e-300 * k as f64
                        },
                    ],
                )
            })
            .collect();
        let shared = Shared::default();
        let mut w = ParquetWriter::new(shared.clone());
        w.start(&columns).unwrap();
        for (t, r) in &rows {
            w.row(*t, r).unwrap();
        }
        w.finish().unwrap();
        let bytes = shared.0.lock().unwrap().clone();
        assert_eq!(&bytes[..4], b"PAR1");
        let (names, back, groups) = read_back(bytes);
        assert_eq!(groups, 3);
        assert_eq!(names, ["time", "a.x", "b.\"y\"", "c"]);
        assert_eq!(back.len(), n);
        for ((t, r), b) in rows.iter().zip(&back) {
            let want: Vec<u64> = std::iter::once(t).chain(r).map(|x| x.to_bits()).collect();
            let got: Vec<u64> = b.iter().map(|x| x.to_bits()).collect();
            assert_eq!(got, want);
        }
    }

    #[test]
    fn pages_are_byte_split_and_lz4_without_dictionaries() {
        let shared = Shared::default();
        let mut w = ParquetWriter::new(shared.clone());
        w.start(&["x".into()]).unwrap();
        for k in 0..1000 {
            w.row(k as f64, &[(k as f64).sqrt()]).unwrap();
        }
        w.finish().unwrap();
        let mut f = tempfile::tempfile().unwrap();
        f.write_all(&shared.0.lock().unwrap()).unwrap();
        let r = SerializedFileReader::new(f).unwrap();
        for c in r.metadata().row_group(0).columns() {
            assert_eq!(c.compression(), Compression::LZ4_RAW);
            let encodings: Vec<Encoding> = c.encodings().collect();
            assert!(
                encodings.contains(&Encoding::BYTE_STREAM_SPLIT),
                "{encodings:?}"
            );
            assert!(
                !encodings
                    .iter()
                    .any(|e| matches!(e, Encoding::RLE_DICTIONARY | Encoding::PLAIN_DICTIONARY)),
                "{encodings:?}"
            );
            assert_eq!(c.dictionary_page_offset(), None);
        }
    }

    #[test]
    fn a_run_without_rows_is_a_valid_empty_file() {
        let shared = Shared::default();
        let mut w = ParquetWriter::new(shared.clone());
        w.start(&["x".into()]).unwrap();
        w.finish().unwrap();
        let (names, rows, _) = read_back(shared.0.lock().unwrap().clone());
        assert_eq!(names, ["time", "x"]);
        assert!(rows.is_empty());
    }

    #[test]
    fn a_row_of_another_width_is_refused() {
        refuses_a_row_of_another_width(&mut ParquetWriter::new(Shared::default()));
    }

    #[test]
    fn a_write_error_reaches_the_run() {
        gives_a_write_error_to_the_run(&mut ParquetWriter::new(Failing), 4 * ROW_GROUP_ROWS);
    }
}
