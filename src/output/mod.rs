//! Output files: particle frames (CSV with units, VTK `.vtu` plus a `.pvd` time
//! series for ParaView) and the run summary `run.json`. Every file is written to a
//! temporary name and renamed, so no reader ever sees a half-written file;
//! checkpoints (`checkpoint`) are also fsynced. Frames are written by a thread of
//! their own (`frame_writer`), so the time loop does not wait on the disk.

pub mod atomic;
pub mod checkpoint;
pub mod columns;
pub mod float_text;
pub mod fnv;
pub mod frame_writer;
pub mod frames;
pub mod run_summary;
pub mod vtu;

pub use atomic::write_atomic;
pub use frame_writer::FrameWriter;
pub use run_summary::RunSummary;
