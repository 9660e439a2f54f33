//! A little-endian CDR encoder: the serialization ROS 2 middlewares
//! (Fast DDS, Cyclone DDS) write and rosbag2 stores with the `cdr`
//! serialization format.
//!
//! ## The encoding (XCDR version 1, plain CDR)
//! - A 4-byte encapsulation header: `00 01` (`CDR_LE`, little-endian)
//!   and two option bytes `00 00`.
//! - Every primitive is aligned to its own size (1, 2, 4 or 8 bytes),
//!   counted from the end of the header, with zero padding.
//! - A string is a `uint32` length that counts the terminating NUL, the
//!   UTF-8 bytes, then the NUL.
//! - An unbounded or bounded sequence is a `uint32` element count, then
//!   the elements; a fixed array is its elements alone. A nested message
//!   is its fields in order, with no header of its own.
//!
//! Only what the bag's messages use is here: `int32`, `uint32`,
//! `float64`, strings, and sequences of `float64` and strings. The tests
//! decode every message with a decoder driven by the vendored `.msg`
//! definitions, and `.ci/run` with rosbags' deserializer.
//!
//! ## References
//! - OMG, *Common Object Request Broker Architecture (CORBA) Specification*
//!   v3.3, part 2, §9.3 "CDR transfer syntax" (alignment, strings,
//!   sequences).
//! - OMG, *DDS-XTypes* v1.3, §7.6.3 (the encapsulation identifiers,
//!   `CDR_LE` = `0x0001`).

/// A CDR message being written.
#[derive(Debug, Clone)]
pub struct Writer {
    bytes: Vec<u8>,
}

/// The encapsulation header: `CDR_LE`, no options.
const HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

impl Default for Writer {
    fn default() -> Self {
        Self::new()
    }
}

impl Writer {
    /// An empty message (the header alone).
    #[must_use]
    pub fn new() -> Self {
        Self {
            bytes: HEADER.to_vec(),
        }
    }

    /// Pads with zeros to a multiple of `size` after the header.
    fn align(&mut self, size: usize) {
        let offset = self.bytes.len() - HEADER.len();
        let pad = (size - offset % size) % size;
        self.bytes.resize(self.bytes.len() + pad, 0);
    }

    /// An `int32`.
    pub fn i32(&mut self, v: i32) -> &mut Self {
        self.align(4);
        self.bytes.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A `uint32`.
    pub fn u32(&mut self, v: u32) -> &mut Self {
        self.align(4);
        self.bytes.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A `float64`.
    pub fn f64(&mut self, v: f64) -> &mut Self {
        self.align(8);
        self.bytes.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A sequence's length (the elements follow).
    ///
    /// # Panics
    /// If `len` does not fit a `uint32` (more than 4 billion elements,
    /// which no message here holds).
    pub fn count(&mut self, len: usize) -> &mut Self {
        self.u32(u32::try_from(len).expect("a CDR sequence holds at most u32::MAX elements"))
    }

    /// A `string`.
    pub fn string(&mut self, s: &str) -> &mut Self {
        self.count(s.len() + 1);
        self.bytes.extend_from_slice(s.as_bytes());
        self.bytes.push(0);
        self
    }

    /// A `float64[]`.
    pub fn f64s(&mut self, values: &[f64]) -> &mut Self {
        self.count(values.len());
        for v in values {
            self.f64(*v);
        }
        self
    }

    /// A `string[]`.
    pub fn strings<S: AsRef<str>>(&mut self, values: &[S]) -> &mut Self {
        self.count(values.len());
        for v in values {
            self.string(v.as_ref());
        }
        self
    }

    /// The message's bytes.
    #[must_use]
    pub fn finish(self) -> Vec<u8> {
        self.bytes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bytes written out by hand from the rules above.
    #[test]
    fn alignment_counts_from_after_the_header_and_strings_count_their_nul() {
        let mut w = Writer::new();
        w.string("ab").f64(1.0).u32(7);
        let bytes = w.finish();
        let mut expected = vec![0, 1, 0, 0];
        expected.extend_from_slice(&3u32.to_le_bytes());
        expected.extend_from_slice(b"ab\0");
        // 7 bytes after the header: one byte of padding to 8.
        expected.push(0);
        expected.extend_from_slice(&1.0f64.to_le_bytes());
        expected.extend_from_slice(&7u32.to_le_bytes());
        assert_eq!(bytes, expected);
        // An empty string is its length 1 and the NUL.
        let mut w = Writer::new();
        w.string("");
        assert_eq!(w.finish(), [0, 1, 0, 0, 1, 0, 0, 0, 0]);
    }
}
