//! [`Observer`]: what the run loop tells the outside world (rows, progress, the end), and the
//! observers this crate provides: [`CsvWriter`] and [`LastValues`]. A progress bar is the CLI's own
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
    /// The recorded values at a communication point (row 0 after initialization).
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
    line: String,
    fmt: ryu::Buffer,
}

impl<W: Write> CsvWriter<W> {
    /// A writer into `out` (give it a `BufWriter` for files).
    pub fn new(out: W) -> Self {
        CsvWriter {
            out,
            line: String::new(),
            fmt: ryu::Buffer::new(),
        }
    }

    /// The inner writer.
    pub fn into_inner(self) -> W {
        self.out
    }
}

fn io(e: std::io::Error) -> Error {
    Error::Io(e.to_string())
}

impl<W: Write> Observer for CsvWriter<W> {
    fn start(&mut self, columns: &[String]) -> Result<(), Error> {
        let mut header = String::from("\"time\"");
        for c in columns {
            header.push_str(&format!(",\"{}\"", c.replace('"', "\"\"")));
        }
        self.line.reserve(32 * (columns.len() + 1));
        writeln!(self.out, "{header}").map_err(io)
    }
    fn row(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        self.line.clear();
        self.line.push_str(self.fmt.format(time));
        for x in values {
            self.line.push(',');
            self.line.push_str(self.fmt.format(*x));
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes()).map_err(io)
    }
    fn finish(&mut self) -> Result<(), Error> {
        self.out.flush().map_err(io)
    }
}

/// Keeps the last row only (it asks for no rows: the run reads the values once, at the end).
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
