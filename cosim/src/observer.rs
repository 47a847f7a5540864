//! [`Observer`]: what the run loop tells the outside world (rows, progress, the end), and the
//! observers this crate provides: [`CsvWriter`], [`BackgroundCsv`] and [`LastValues`]. A progress bar is the CLI's own
//! observer; the library prints nothing.

use crate::Error;
use std::io::Write;

/// Receives what a run produces. Every method but [`Observer::row`] has a default that does
/// nothing.
pub trait Observer {
    /// Before the first row: the names of the recorded columns (without time).
    fn start(&mut self, _columns: &[String]) -> Result<(), Error> {
        Ok(())
    }
    /// Whether this observer needs the rows at every communication point. When no observer does,
    /// the run reads the recorded variables only once, at the end.
    fn wants_rows(&self) -> bool {
        true
    }
    /// The recorded values at a communication point (row 0 after initialization). An observer
    /// that does not want rows gets one call, at the end, with the final values (when they could
    /// be read).
    fn row(&mut self, time: f64, values: &[f64]) -> Result<(), Error>;
    /// After each step: `done` of `total` steps, at simulated time `time`.
    fn progress(&mut self, _done: u64, _total: u64, _time: f64) {}
    /// At the end, after an error too (then with the rows so far).
    fn finish(&mut self) -> Result<(), Error> {
        Ok(())
    }
}

/// Writes the rows as CSV: a quoted header `"time","inst.var",...`, then one line per row with
/// every number in the shortest form that reads back bit for bit (ryu).
pub struct CsvWriter<W: Write> {
    out: W,
    line: Vec<u8>,
    fmt: zmij::Buffer,
}

/// A CSV field in quotes, a quote inside it doubled.
pub(crate) fn quote(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
}

/// The CSV header line, newline included: `"time"` and every column, quoted.
fn header_line(columns: &[String]) -> String {
    let mut header = String::from("\"time\"");
    for c in columns {
        header.push(',');
        header.push_str(&quote(c));
    }
    header.push('\n');
    header
}

/// Append one CSV line: `time`, then every value, comma-separated, and the newline.
fn push_row(text: &mut Vec<u8>, fmt: &mut zmij::Buffer, time: f64, values: &[f64]) {
    push_number(text, fmt, time);
    for x in values {
        text.push(b',');
        push_number(text, fmt, *x);
    }
    text.push(b'\n');
}

/// Append `x` in the shortest form that reads back bit for bit, as ryu writes it ("1e21", "NaN",
/// "inf", "-inf"). The digits come from zmij, which finds the same shortest digits as ryu in less
/// time (formatting is most of the cost of recording every output) but writes a positive exponent
/// with a sign ("1e+21"): the sign is left out, so the CSV is byte for byte what it was. The sign
/// can only be in the last five bytes ("e+308").
fn push_number(text: &mut Vec<u8>, fmt: &mut zmij::Buffer, x: f64) {
    let s = fmt.format(x).as_bytes();
    let tail = s.len().saturating_sub(5);
    match s[tail..].iter().position(|&b| b == b'+') {
        Some(i) => {
            text.extend_from_slice(&s[..tail + i]);
            text.extend_from_slice(&s[tail + i + 1..]);
        }
        None => text.extend_from_slice(s),
    }
}

impl<W: Write> CsvWriter<W> {
    /// A writer into `out` (give it a `BufWriter` for files).
    pub fn new(out: W) -> Self {
        CsvWriter {
            out,
            line: Vec::new(),
            fmt: zmij::Buffer::new(),
        }
    }

    /// The inner writer.
    pub fn into_inner(self) -> W {
        self.out
    }
}

fn io(source: std::io::Error) -> Error {
    Error::File {
        context: "writing the CSV".into(),
        source,
    }
}

impl<W: Write> Observer for CsvWriter<W> {
    fn start(&mut self, columns: &[String]) -> Result<(), Error> {
        self.out
            .write_all(header_line(columns).as_bytes())
            .map_err(io)
    }
    fn row(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        self.line.clear();
        push_row(&mut self.line, &mut self.fmt, time, values);
        self.out.write_all(&self.line).map_err(io)
    }
    fn finish(&mut self) -> Result<(), Error> {
        self.out.flush().map_err(io)
    }
}

/// CSV like [`CsvWriter`]'s, formatted and written off the stepping thread: rows are handed over
/// in batches to formatter threads (one core fewer than the machine has, at least 1 and at most 2:
/// on two cores a second formatter takes time from the stepping thread), whose text a
/// writer thread writes in the order of the batches. Recording then costs the stepping thread
/// little more than a copy of each row (formatting every number is most of the cost of a full
/// recording). For files the CLI writes; the bytes are the same as [`CsvWriter`]'s.
pub struct BackgroundCsv {
    batch: Vec<f64>,
    width: usize,
    next: usize,
    to_formatters: Vec<std::sync::mpsc::SyncSender<Vec<f64>>>,
    header: Option<std::sync::mpsc::SyncSender<Vec<u8>>>,
    threads: Vec<std::thread::JoinHandle<Result<(), Error>>>,
    out: Option<Box<dyn Write + Send>>,
}

/// Rows per batch handed to a formatter.
const BATCH_ROWS: usize = 512;

impl BackgroundCsv {
    /// A writer into `out`; the threads start with [`Observer::start`].
    pub fn new<W: Write + Send + 'static>(out: W) -> BackgroundCsv {
        BackgroundCsv {
            batch: Vec::new(),
            width: 0,
            next: 0,
            to_formatters: Vec::new(),
            header: None,
            threads: Vec::new(),
            out: Some(Box::new(out)),
        }
    }

    fn spawn(&mut self, width: usize) {
        use std::sync::mpsc::sync_channel;
        let n = std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
            .saturating_sub(1)
            .clamp(1, 2);
        let mut from_formatters = Vec::new();
        for _ in 0..n {
            // At most a few batches in flight: a slow disk slows the run instead of filling memory.
            let (tx, rx) = sync_channel::<Vec<f64>>(2);
            let (txt, rxt) = sync_channel::<Vec<u8>>(2);
            self.to_formatters.push(tx);
            from_formatters.push(rxt);
            self.threads.push(std::thread::spawn(move || {
                let mut fmt = zmij::Buffer::new();
                for rows in rx {
                    // 17 digits, a point, an exponent and a comma: mostly 21 to 25 bytes.
                    let mut text = Vec::with_capacity(rows.len() * 25);
                    for r in rows.chunks_exact(width + 1) {
                        push_row(&mut text, &mut fmt, r[0], &r[1..]);
                    }
                    if txt.send(text).is_err() {
                        break;
                    }
                }
                Ok(())
            }));
        }
        let (htx, hrx) = sync_channel::<Vec<u8>>(1);
        self.header = Some(htx);
        let mut out = self.out.take().unwrap_or_else(|| Box::new(std::io::sink()));
        self.threads.push(std::thread::spawn(move || {
            for h in hrx.iter().take(1) {
                out.write_all(&h).map_err(io)?;
            }
            // Batch k came from formatter k mod n: reading them round-robin keeps the order.
            'batches: loop {
                for rx in &from_formatters {
                    match rx.recv() {
                        Ok(text) => out.write_all(&text).map_err(io)?,
                        Err(_) => break 'batches,
                    }
                }
            }
            out.flush().map_err(io)
        }));
    }

    /// Hand a batch to the next formatter; if the threads have stopped, their error.
    fn send(&mut self, rows: Vec<f64>) -> Result<(), Error> {
        let k = self.next % self.to_formatters.len().max(1);
        self.next += 1;
        match self.to_formatters.get(k).map(|tx| tx.send(rows)) {
            Some(Ok(())) => Ok(()),
            _ => self
                .join()
                .and(Err(Error::Io("the CSV writer threads stopped".into()))),
        }
    }

    fn join(&mut self) -> Result<(), Error> {
        self.to_formatters.clear();
        self.header = None;
        let mut result = Ok(());
        for t in self.threads.drain(..) {
            let r = t
                .join()
                .unwrap_or_else(|_| Err(Error::Io("a CSV writer thread panicked".into())));
            if result.is_ok() {
                result = r;
            }
        }
        result
    }
}

impl Observer for BackgroundCsv {
    fn start(&mut self, columns: &[String]) -> Result<(), Error> {
        self.width = columns.len();
        self.batch = Vec::with_capacity(BATCH_ROWS * (self.width + 1));
        self.spawn(self.width);
        let header = header_line(columns);
        let sent = self.header.take().map(|h| h.send(header.into_bytes()));
        match sent {
            Some(Ok(())) => Ok(()),
            _ => self
                .join()
                .and(Err(Error::Io("the CSV writer thread stopped".into()))),
        }
    }
    fn row(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        // The formatters cut the batch into rows of the header's width.
        if values.len() != self.width {
            return Err(Error::System(format!(
                "a row of {} values for {} columns",
                values.len(),
                self.width
            )));
        }
        self.batch.push(time);
        self.batch.extend_from_slice(values);
        if self.batch.len() >= BATCH_ROWS * (self.width + 1) {
            let full = std::mem::replace(
                &mut self.batch,
                Vec::with_capacity(BATCH_ROWS * (self.width + 1)),
            );
            self.send(full)?;
        }
        Ok(())
    }
    fn finish(&mut self) -> Result<(), Error> {
        if !self.batch.is_empty() {
            let rest = std::mem::take(&mut self.batch);
            self.send(rest)?;
        }
        self.join()
    }
}

impl Drop for BackgroundCsv {
    fn drop(&mut self) {
        // A run that ended without finish (an error before the first row): end the thread.
        let _ = self.join();
    }
}

/// The recorder of a run into the file at `path`, as the CLI writes it: Parquet (`ParquetWriter`,
/// with the cargo feature `parquet`; without it an error) when the name ends in `.parquet` (in any
/// case), else CSV ([`BackgroundCsv`]). Missing parent folders are created.
pub fn file_recorder(path: &std::path::Path) -> Result<Box<dyn Observer>, Error> {
    let file_error = |p: &std::path::Path| {
        let context = p.display().to_string();
        move |source| Error::File { context, source }
    };
    if let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(d).map_err(file_error(d))?;
    }
    let parquet = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("parquet"));
    #[cfg(not(feature = "parquet"))]
    if parquet {
        return Err(Error::System(format!(
            "{}: this cosim was built without Parquet output (the cargo feature `parquet`, on by \
             default: cargo build --release -p cosim)",
            path.display()
        )));
    }
    let w = std::io::BufWriter::new(std::fs::File::create(path).map_err(file_error(path))?);
    #[cfg(feature = "parquet")]
    if parquet {
        return Ok(Box::new(crate::ParquetWriter::new(w)));
    }
    Ok(Box::new(BackgroundCsv::new(w)))
}

/// Keeps the final values only (it asks for no rows, so a run with no other observer of rows reads
/// the recorded variables once, at the end).
#[derive(Debug, Default, Clone)]
pub struct LastValues {
    /// Time of the last row.
    pub time: f64,
    /// Values of the last row.
    pub values: Vec<f64>,
}

impl Observer for LastValues {
    fn wants_rows(&self) -> bool {
        false
    }
    fn row(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        self.time = time;
        self.values.clear();
        self.values.extend_from_slice(values);
        Ok(())
    }
}

/// Writers and checks the tests of every recorder share (CSV here, Parquet in [`crate::parquet`]).
#[cfg(test)]
pub(crate) mod testing {
    use super::*;

    /// A writer whose bytes the test can read after a writer thread handed it back.
    #[derive(Clone, Default)]
    pub(crate) struct Shared(pub(crate) std::sync::Arc<std::sync::Mutex<Vec<u8>>>);
    impl Write for Shared {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            self.0.lock().unwrap().extend_from_slice(b);
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    /// A disk that is full.
    pub(crate) struct Failing;
    impl Write for Failing {
        fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
            Err(std::io::Error::other("disk full"))
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    /// A recorder refuses a row whose width is not its header's, and finishes after it.
    pub(crate) fn refuses_a_row_of_another_width(o: &mut dyn Observer) {
        o.start(&["a".into(), "b".into()]).unwrap();
        assert!(o.row(0.0, &[1.0, 2.0]).is_ok());
        let e = o.row(0.0, &[1.0]).unwrap_err();
        assert!(e.to_string().contains("1 values for 2 columns"), "{e}");
        o.finish().unwrap();
    }

    /// A recorder writing into [`Failing`] gives the write error to the run, by a row or at the
    /// end, within `rows` rows.
    pub(crate) fn gives_a_write_error_to_the_run(o: &mut dyn Observer, rows: usize) {
        let mut result = o.start(&["x".into()]);
        for k in 0..rows {
            if result.is_err() {
                break;
            }
            result = o.row(k as f64, &[k as f64]);
        }
        let e = result.and_then(|()| o.finish()).unwrap_err();
        assert!(e.to_string().contains("disk full"), "{e}");
    }
}

#[cfg(test)]
mod tests {
    use super::testing::*;
    use super::*;

    /// `push_number` writes what ryu's checked formatter writes, for the special values and for
    /// numbers spread over every exponent (a bit pattern walked by a multiplicative step), each
    /// appended after text already in the buffer and at a capacity boundary.
    #[test]
    fn numbers_are_written_as_ryu_formats_them() {
        let mut bits: u64 = 0x0123_4567_89ab_cdef;
        let walked = (0..20_000).map(|_| {
            bits = bits.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            f64::from_bits(bits)
        });
        let special = [
            0.0,
            -0.0,
            1.0,
            -1.5,
            0.1,
            1e21,
            1e-7,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            f64::from_bits(1),
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut reference = ryu::Buffer::new();
        for x in special.into_iter().chain(walked) {
            let mut text = b"a,".to_vec();
            text.shrink_to_fit();
            push_number(&mut text, &mut zmij::Buffer::new(), x);
            assert_eq!(
                std::str::from_utf8(&text).expect("utf-8"),
                format!("a,{}", reference.format(x)),
                "{:#x}",
                x.to_bits()
            );
        }
    }

    #[test]
    fn csv_quotes_the_header_and_writes_round_trip_numbers() {
        let mut w = CsvWriter::new(Vec::new());
        w.start(&["a.x".into(), "b.\"y\"".into()]).unwrap();
        w.row(0.1, &[1.0 / 3.0, -0.0]).unwrap();
        w.finish().unwrap();
        let text = String::from_utf8(w.into_inner()).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("\"time\",\"a.x\",\"b.\"\"y\"\"\""));
        let row: Vec<f64> = lines
            .next()
            .unwrap()
            .split(',')
            .map(|x| x.parse().unwrap())
            .collect();
        assert_eq!(row[1].to_bits(), (1.0f64 / 3.0).to_bits());
        assert_eq!(row[2].to_bits(), (-0.0f64).to_bits());
        assert_eq!(lines.next(), None);
    }

    /// Counts flushes.
    #[derive(Default)]
    struct Flushes(usize);
    impl Write for Flushes {
        fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
            Ok(b.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            self.0 += 1;
            Ok(())
        }
    }

    #[test]
    fn the_csv_writer_flushes_at_the_end() {
        let mut w = CsvWriter::new(Flushes::default());
        w.start(&["a".into()]).unwrap();
        w.row(0.0, &[1.0]).unwrap();
        assert_eq!(w.out.0, 0);
        w.finish().unwrap();
        assert_eq!(w.into_inner().0, 1);
    }

    #[test]
    fn the_background_writer_writes_the_same_bytes_in_order() {
        let columns: Vec<String> = vec!["a".into(), "b".into(), "c".into()];
        let rows: Vec<(f64, Vec<f64>)> = (0..2000)
            .map(|k| {
                (
                    k as f64 * 1e-3,
                    vec![k as f64 / 7.0, -(k as f64), 1e-300 * k as f64],
                )
            })
            .collect();
        let mut sync = CsvWriter::new(Vec::new());
        let shared = Shared::default();
        let mut bg = BackgroundCsv::new(shared.clone());
        for o in [&mut sync as &mut dyn Observer, &mut bg] {
            o.start(&columns).unwrap();
            for (t, r) in &rows {
                o.row(*t, r).unwrap();
            }
            o.finish().unwrap();
        }
        let a = sync.into_inner();
        let b = shared.0.lock().unwrap().clone();
        assert_eq!(a.len(), b.len());
        assert!(
            a == b,
            "same bytes, rows in order (2000 rows span several batches)"
        );
    }

    #[test]
    fn the_file_recorder_makes_the_folders_and_follows_the_extension() {
        let dir = tempfile::tempdir().unwrap();
        let mut cases = vec![("a/b/run.csv", &b"\"time\""[..])];
        if cfg!(feature = "parquet") {
            cases.push(("c/run.PARQUET", b"PAR1"));
        }
        for (name, magic) in cases {
            let path = dir.path().join(name);
            let mut r = file_recorder(&path).unwrap();
            r.start(&["x".into()]).unwrap();
            r.row(0.0, &[1.5]).unwrap();
            r.finish().unwrap();
            assert!(std::fs::read(&path).unwrap().starts_with(magic), "{name}");
        }
    }

    #[cfg(not(feature = "parquet"))]
    #[test]
    fn without_the_parquet_feature_a_parquet_file_is_a_clear_error() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.parquet");
        let e = file_recorder(&path).err().unwrap();
        assert!(
            e.to_string().contains("built without Parquet output"),
            "{e}"
        );
        assert!(!path.exists(), "no file made");
    }

    #[test]
    fn the_background_writer_refuses_a_row_of_another_width() {
        refuses_a_row_of_another_width(&mut BackgroundCsv::new(Shared::default()));
    }

    #[test]
    fn a_write_error_of_the_background_writer_reaches_the_run() {
        gives_a_write_error_to_the_run(&mut BackgroundCsv::new(Failing), 10 * BATCH_ROWS);
    }
}
