//! Map file readers and writers: MovingAI `.map`/`.scen`, the 0/1 matrix text of the ACO
//! literature, and ROS map_server YAML + PGM.
//!
//! This is the only file IO in `antnav-grid`. Readers come in pairs: `parse_*(text, source)` works
//! on a string and names `source` in its errors; `read_*(path)` reads the file and names the path.
//! Top-left row orders of the files are converted to the grid's bottom-origin storage here.
//! Every reader rejects malformed input with a [`MapError`] that names the file and the 1-based
//! line; none panics.

mod error;
pub mod matrix;
pub mod movingai;
pub mod ros;

pub use error::MapError;
pub(crate) use error::{Src, last_line, numbered_lines, read_bytes, read_text, shown};
