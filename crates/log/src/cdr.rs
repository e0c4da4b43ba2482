//! A small CDR encoder (little endian, the `ros2msg` schemas' wire format) and the `ros2msg`
//! schema text of a channel of `float64` fields stamped with a `builtin_interfaces/Time`.
//!
//! CDR: a 4-byte encapsulation header (`00 01 00 00`: CDR, little endian, no options), then
//! each field aligned to its own size, counted from the end of the header.

use padsim_testbench::LogField;

/// The encapsulation header of little-endian plain CDR.
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Writes CDR fields into a reused buffer.
#[derive(Debug, Default)]
pub struct CdrWriter {
    buf: Vec<u8>,
}

impl CdrWriter {
    /// An empty writer.
    pub fn new() -> CdrWriter {
        CdrWriter::default()
    }

    /// Start a message: the buffer cleared and the header written.
    #[inline]
    pub fn begin(&mut self) {
        self.buf.clear();
        self.buf.extend_from_slice(&CDR_LE_HEADER);
    }

    /// Pad to a multiple of `n` bytes after the header.
    #[inline]
    fn align(&mut self, n: usize) {
        let off = self.buf.len() - CDR_LE_HEADER.len();
        let pad = (n - off % n) % n;
        self.buf.resize(self.buf.len() + pad, 0);
    }

    /// An `int32`.
    #[inline]
    pub fn i32(&mut self, v: i32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `uint32`.
    #[inline]
    pub fn u32(&mut self, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `uint8`.
    #[inline]
    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }

    /// A `float64`.
    #[inline]
    pub fn f64(&mut self, v: f64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `string`: `uint32` length including the terminating NUL, the bytes, the NUL.
    pub fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }

    /// A `builtin_interfaces/Time` (`int32 sec`, `uint32 nanosec`) of `t_ns` nanoseconds.
    #[inline]
    pub fn time(&mut self, t_ns: u64) {
        self.i32((t_ns / 1_000_000_000) as i32);
        self.u32((t_ns % 1_000_000_000) as u32);
    }

    /// The message so far.
    pub fn bytes(&self) -> &[u8] {
        &self.buf
    }
}

/// The separator between a `ros2msg` schema's message and the definitions it depends on.
const SEPARATOR: &str =
    "================================================================================";

/// The `ros2msg` schema of a stamped message of `float64` `fields`, documented by
/// `description` (comment lines).
pub fn ros2msg_schema(description: &str, fields: &[LogField]) -> String {
    let mut s = String::new();
    for line in description.lines() {
        s.push_str("# ");
        s.push_str(line);
        s.push('\n');
    }
    s.push_str("# timestamp: the message's log time\n");
    s.push_str("builtin_interfaces/Time timestamp\n");
    for f in fields {
        s.push_str(&format!("float64 {} # {}\n", f.name, f.unit));
    }
    s.push_str(SEPARATOR);
    s.push('\n');
    s.push_str("MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n");
    s
}

/// A ROS 2 message type name for a topic: `/platform/error_angle` →
/// `padsim_msgs/msg/PlatformErrorAngle`.
pub fn type_name(topic: &str) -> String {
    let mut name = String::new();
    let mut upper = true;
    for c in topic.chars() {
        if c.is_ascii_alphanumeric() {
            if upper {
                name.push(c.to_ascii_uppercase());
            } else {
                name.push(c);
            }
            upper = false;
        } else {
            upper = true;
        }
    }
    if name.starts_with(|c: char| c.is_ascii_digit()) || name.is_empty() {
        name.insert(0, 'T');
    }
    format!("padsim_msgs/msg/{name}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_aligned_to_their_size_after_the_header() {
        let mut w = CdrWriter::new();
        w.begin();
        w.u8(7);
        w.f64(1.5);
        w.u8(1);
        w.i32(-2);
        // header, u8 at 0, pad to 8, f64 at 8..16, u8 at 16, pad to 20, i32 at 20..24
        let b = w.bytes();
        assert_eq!(&b[..4], &CDR_LE_HEADER);
        assert_eq!(b.len(), 4 + 24);
        assert_eq!(b[4], 7);
        assert_eq!(&b[5..12], &[0; 7]);
        assert_eq!(&b[12..20], &1.5f64.to_le_bytes());
        assert_eq!(b[20], 1);
        assert_eq!(&b[24..28], &(-2i32).to_le_bytes());
    }

    #[test]
    fn a_stamped_message_is_time_then_doubles() {
        let mut w = CdrWriter::new();
        w.begin();
        w.time(3_000_000_007);
        w.f64(-0.25);
        let b = w.bytes();
        assert_eq!(b.len(), 4 + 8 + 8);
        assert_eq!(&b[4..8], &3i32.to_le_bytes());
        assert_eq!(&b[8..12], &7u32.to_le_bytes());
        assert_eq!(&b[12..20], &(-0.25f64).to_le_bytes());
    }

    #[test]
    fn strings_carry_their_nul() {
        let mut w = CdrWriter::new();
        w.begin();
        w.string("ab");
        assert_eq!(&w.bytes()[4..], &[3, 0, 0, 0, b'a', b'b', 0]);
    }

    #[test]
    fn type_names_are_ros_style() {
        assert_eq!(
            type_name("/platform/error_angle"),
            "padsim_msgs/msg/PlatformErrorAngle"
        );
        assert_eq!(
            type_name("/procedure/gyro-drift-filter/tau_10s"),
            "padsim_msgs/msg/ProcedureGyroDriftFilterTau10s"
        );
    }
}
