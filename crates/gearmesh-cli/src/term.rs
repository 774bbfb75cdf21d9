//! Writing to the terminal.

use std::io::Write;

/// Writes `text` to `out`; a closed pipe (`gearmesh example | head`) is not an error.
pub fn print(out: &mut dyn Write, text: &str) -> anyhow::Result<()> {
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}
