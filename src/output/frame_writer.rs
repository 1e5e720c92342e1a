//! The frame series of a run: `DIR/frames/frame_NNNNN.csv` and `.vtu`, and
//! `DIR/frames.pvd` rewritten after each frame (so it always lists complete frames
//! only). Frames are formatted and written (each file to a temporary name, fsynced,
//! renamed) by a writer thread, so the time loop does not wait on the disk; at most
//! [`QUEUED`] frames wait for it. [`FrameWriter::flush`] waits until every frame
//! handed over is on disk (before a checkpoint or `run.json` names them) and
//! returns the first write error; a write after an error returns that error.

use super::atomic::write_atomic;
use super::frames::{frame_csv_with, ExtraColumn};
use super::vtu::{pvd_document, vtu_document};
use crate::error::{Result, SphError};
use crate::particles::Particles;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, SyncSender};
use std::thread::JoinHandle;

/// Frames handed over and not yet taken up by the writer thread.
pub const QUEUED: usize = 1;

/// An extra column owned by a queued frame: header with unit, VTK name, values.
#[derive(Debug, Clone)]
pub struct OwnedColumn {
    pub header: &'static str,
    pub name: &'static str,
    pub values: Vec<f64>,
}

/// One frame for the writer thread.
struct Job {
    index: usize,
    particles: Particles,
    extra: Vec<OwnedColumn>,
    /// The `.pvd` entries up to and including this frame, the last one naming its
    /// `.vtu` file (when `.vtu` is on).
    pvd: Option<Vec<(f64, String)>>,
}

/// A frame file's name relative to the run folder.
fn frame_name(index: usize, ext: &str) -> String {
    format!("frames/frame_{index:05}.{ext}")
}

struct Worker {
    tx: SyncSender<Job>,
    handle: JoinHandle<Result<()>>,
}

/// Writes numbered frames into an output folder.
pub struct FrameWriter {
    dir: PathBuf,
    entries: Vec<(f64, String)>,
    /// Also write `.vtu` files (default true).
    pub vtu: bool,
    worker: Option<Worker>,
    /// The first write error, returned by every later call.
    failed: Option<String>,
}

impl std::fmt::Debug for FrameWriter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FrameWriter").field("dir", &self.dir).field("frames", &self.entries.len()).field("vtu", &self.vtu).finish()
    }
}

fn write_job(dir: &Path, job: &Job) -> Result<()> {
    let cols: Vec<ExtraColumn> = job.extra.iter().map(|c| ExtraColumn { header: c.header, name: c.name, values: &c.values }).collect();
    write_atomic(&dir.join(frame_name(job.index, "csv")), frame_csv_with(&job.particles, &cols).as_bytes())?;
    if let Some((pvd, (_, vtu))) = job.pvd.as_ref().and_then(|e| Some((e, e.last()?))) {
        write_atomic(&dir.join(vtu), &vtu_document(&job.particles, &cols))?;
        write_atomic(&dir.join("frames.pvd"), pvd_document(pvd).as_bytes())?;
    }
    Ok(())
}

impl FrameWriter {
    /// Create `dir/frames/`.
    pub fn new(dir: &Path) -> Result<Self> {
        let frames = dir.join("frames");
        std::fs::create_dir_all(&frames).map_err(|e| SphError::io(&frames, e))?;
        Ok(Self { dir: dir.to_path_buf(), entries: Vec::new(), vtu: true, worker: None, failed: None })
    }

    /// Continue a series whose first frames are `entries` ((time [s], `.vtu`
    /// name) as [`FrameWriter::entries`] gave them): frame files numbered from
    /// `entries.len()` on, left by an interrupted run, are deleted, as they will
    /// be written again.
    pub fn resume(dir: &Path, entries: Vec<(f64, String)>, vtu: bool) -> Result<Self> {
        let mut w = Self::new(dir)?;
        w.vtu = vtu;
        let frames = dir.join("frames");
        let rd = std::fs::read_dir(&frames).map_err(|e| SphError::io(&frames, e))?;
        for e in rd.filter_map(|e| e.ok()) {
            let name = e.file_name().to_string_lossy().into_owned();
            let index = name.strip_prefix("frame_").and_then(|r| r.split('.').next()).and_then(|k| k.parse::<usize>().ok());
            if index.is_some_and(|k| k >= entries.len()) {
                std::fs::remove_file(e.path()).map_err(|err| SphError::io(e.path(), err))?;
            }
        }
        w.entries = entries;
        if w.vtu {
            write_atomic(&dir.join("frames.pvd"), pvd_document(&w.entries).as_bytes())?;
        }
        Ok(w)
    }

    /// The frames handed over: (time [s], `.vtu` name or empty).
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// Number of frames handed over.
    pub fn count(&self) -> usize {
        self.entries.len()
    }

    fn error(&self) -> SphError {
        SphError::Io { path: self.dir.join("frames"), source: std::io::Error::other(self.failed.clone().unwrap_or_default()) }
    }

    /// Hand over one frame at time t [s] (particles in the order to write) with
    /// extra columns.
    pub fn write(&mut self, particles: Particles, t: f64, extra: Vec<OwnedColumn>) -> Result<()> {
        if self.failed.is_some() {
            return Err(self.error());
        }
        let index = self.entries.len();
        let name = if self.vtu { frame_name(index, "vtu") } else { String::new() };
        self.entries.push((t, name));
        let job = Job { index, particles, extra, pvd: self.vtu.then(|| self.entries.clone()) };
        let worker = match &self.worker {
            Some(w) => w,
            None => {
                let (tx, rx) = sync_channel::<Job>(QUEUED);
                let dir = self.dir.clone();
                let handle = std::thread::Builder::new()
                    .name("frame-writer".into())
                    .spawn(move || rx.into_iter().try_for_each(|job| write_job(&dir, &job)))
                    .map_err(|e| SphError::io(&self.dir, e))?;
                self.worker.insert(Worker { tx, handle })
            }
        };
        if worker.tx.send(job).is_err() {
            // the thread stopped on an error: collect it
            self.flush()?;
        }
        Ok(())
    }

    /// Wait until every frame handed over is written; the first write error.
    pub fn flush(&mut self) -> Result<()> {
        if let Some(Worker { tx, handle }) = self.worker.take() {
            drop(tx);
            match handle.join() {
                Ok(Ok(())) => {}
                Ok(Err(e)) => self.failed = Some(e.to_string()),
                Err(_) => self.failed = Some("the frame writer thread panicked".into()),
            }
        }
        match self.failed {
            Some(_) => Err(self.error()),
            None => Ok(()),
        }
    }
}

impl Drop for FrameWriter {
    /// Frames handed over are still written when a run stops early.
    fn drop(&mut self) {
        let _ = self.flush();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::particles::Phase;

    fn particles(x: f64) -> Particles {
        let mut p = Particles::default();
        p.push_fluid(x, 0.2, 1000.0, 0.4, Phase::Water);
        p.push_wall(0.0, 0.0, 0.0, 1.0);
        p
    }

    #[test]
    fn frames_are_on_disk_after_flush_in_order() {
        let dir = std::env::temp_dir().join(format!("sph_frame_writer_{}", std::process::id()));
        let mut w = FrameWriter::new(&dir).unwrap();
        for k in 0..5 {
            w.write(particles(k as f64), 0.1 * k as f64, vec![OwnedColumn { header: "colour [-]", name: "colour", values: vec![k as f64] }]).unwrap();
        }
        w.flush().unwrap();
        for k in 0..5 {
            let q = crate::output::frames::read_frame_csv(&dir.join(format!("frames/frame_{k:05}.csv"))).unwrap();
            assert_eq!(q.x[0], k as f64);
            assert!(dir.join(format!("frames/frame_{k:05}.vtu")).exists());
        }
        let pvd = std::fs::read_to_string(dir.join("frames.pvd")).unwrap();
        assert_eq!(pvd.matches("<DataSet").count(), 5, "{pvd}");
        assert_eq!(w.count(), 5);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_write_error_is_returned_by_flush_and_later_writes() {
        let dir = std::env::temp_dir().join(format!("sph_frame_writer_err_{}", std::process::id()));
        let mut w = FrameWriter::new(&dir).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        w.write(particles(0.0), 0.0, vec![]).unwrap();
        let e = w.flush().unwrap_err().to_string();
        assert!(e.contains("frame_00000.csv"), "{e}");
        assert!(w.write(particles(1.0), 0.1, vec![]).is_err());
    }
}
