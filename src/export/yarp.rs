//! The timed trajectory as a YARP `yarpdatadumper` folder, which
//! `yarpdataplayer` replays on a port and cgda reads back as a recording.
//!
//! ## The files
//! - `data.log`: one line per row, `<seq> <timestamp> <value…>`,
//!   space-separated, as the dumper writes a Bottle it received: the
//!   envelope's sequence number (the row, from 0), the envelope's
//!   (sender's) time stamp in seconds with six decimals (the dumper's
//!   `std::fixed`), then the joint positions in **degrees** (TEO's
//!   control boards' unit), in the chain's joint order.
//! - `info.log`: `Type: Bottle;`, `Stamp: tx;` (the time stamps are the
//!   sender's, the dumper's default), and the line
//!   `[<time>] <port> [connected]` that names the port the data came
//!   from: the port `yarpdataplayer` opens and writes the rows to.
//!
//! For TEO's right arm the joint order is its control board's
//! (`FrontalRightShoulder SagittalRightShoulder AxialRightShoulder
//! FrontalRightElbow AxialRightWrist FrontalRightWrist`, the
//! `controlboardremapper` axes of teo-configuration-files), which is the
//! embedded chain's order, and the board's ports are under
//! `/teo/rightArm`.
//!
//! **Clock.** Row `r` is at `r / rate` seconds ([`super::row_time`]),
//! written to the microsecond as the dumper writes it; the player
//! replays the differences between time stamps, so starting at 0 is
//! as good as an absolute time.
//!
//! **Values** are written in the shortest form that reads back to the
//! same `f64` (always with a decimal point, so a YARP Bottle parses a
//! float, not an integer), so the only loss in a round trip is the
//! degree conversion's rounding, within a few ulps.
//!
//! ## References
//! - YARP, `yarpdatadumper` (the `data.log` and `info.log` formats,
//!   `Stamp:` and the connection lines) and `yarpdataplayer` (which reads
//!   `Type:` and the port name from `info.log`, and plays every folder
//!   below the one it is given that holds both files).
//! - roboticslab-uc3m/teo-configuration-files, `launchCanBus`
//!   `manipulation-rightArm.ini` (the right arm's axes and wrapper).

use std::fmt::Write as _;

use super::{float, row_time};
use crate::task::TimedSolution;

/// The port TEO's right arm publishes its joint positions on, as a
/// `controlBoard_nws_yarp` wrapper names its state port.
pub const TEO_RIGHT_ARM_STATE: &str = "/teo/rightArm/state:o";

/// A dumper folder's two files.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Dump {
    /// `data.log`.
    pub data: String,
    /// `info.log`.
    pub info: String,
}

/// `timed` as a dumper folder of the port `port`.
#[must_use]
pub fn to_dump(timed: &TimedSolution, port: &str) -> Dump {
    let t = &timed.timed;
    let rate = t.rate_hz();
    let mut data = String::new();
    for r in 0..t.len() {
        let (sec, nanosec) = row_time(r, rate);
        // Microseconds, rounded half up, as `std::fixed` prints them.
        let nanos = u64::from(nanosec) + 500;
        let (sec, micros) = (sec + nanos / 1_000_000_000, (nanos % 1_000_000_000) / 1000);
        let _ = write!(data, "{r} {sec}.{micros:06}");
        for v in t.position(r) {
            let _ = write!(data, " {}", float(v.to_degrees()));
        }
        data.push('\n');
    }
    let info = format!("Type: Bottle;\nStamp: tx;\n[0.000000] {port} [connected]\n");
    Dump { data, info }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::tests::timed_in;
    use crate::guide::{self, Guided};
    use crate::series::{self, ReadOptions};

    /// Written, then read back the way `cgda primitives --degrees` reads
    /// a YARP log: the same rows, times to the microsecond, positions to
    /// the degree conversion's rounding.
    #[test]
    fn a_dump_reads_back_as_the_recording_it_was_written_from() {
        for scene_name in ["teo-paint", "teo-clean"] {
            let (scene, timed, _) = timed_in(scene_name);
            let t = &timed.timed;
            let dump = to_dump(&timed, TEO_RIGHT_ARM_STATE);
            let names: Vec<String> = scene.chain.joint_names().map(String::from).collect();
            let read = series::parse(
                &dump.data,
                "data.log",
                &ReadOptions {
                    names: Some(names.clone()),
                },
            )
            .unwrap();
            assert_eq!(read.len(), t.len());
            for r in 0..t.len() {
                let (sec, nanosec) = row_time(r, t.rate_hz());
                let time = sec as f64 + f64::from(nanosec) * 1e-9;
                assert!((read.times()[r] - time).abs() <= 0.5e-6, "row {r}");
                for (v, q) in read.row(r).iter().zip(t.position(r)) {
                    assert!(
                        (v.to_radians() - q).abs() <= 1e-14,
                        "row {r}: {v} deg, {q} rad"
                    );
                }
            }
            // The reading the commands do: names checked against the
            // chain, degrees converted, resampled to the file's rate.
            let options = guide::ReadOptions {
                degrees: true,
                ..guide::ReadOptions::default()
            };
            let (guided, warnings) = Guided::from_series(&read, &scene.chain, options).unwrap();
            assert!(warnings.is_empty(), "{warnings:?}");
            assert_eq!(guided.joints, names);
            // The median of microsecond steps, in floating point.
            assert!((guided.rate - t.rate_hz()).abs() < 1e-9, "{}", guided.rate);
            assert_eq!(guided.len(), t.len());
            for r in 0..t.len() {
                for (g, q) in guided.sample(r).iter().zip(t.position(r)) {
                    assert!((g - q).abs() <= 1e-12, "{scene_name} row {r}: {g} vs {q}");
                }
            }
        }
    }

    #[test]
    fn info_names_the_type_the_stamp_and_the_port() {
        let (_, timed, _) = timed_in("teo-paint");
        let dump = to_dump(&timed, "/teo/rightArm/state:o");
        assert_eq!(
            dump.info,
            "Type: Bottle;\nStamp: tx;\n[0.000000] /teo/rightArm/state:o [connected]\n"
        );
        // Row 1 at 50 Hz: seq 1, 0.020000 s, six values with a point.
        let line = dump.data.lines().nth(1).unwrap();
        let fields: Vec<&str> = line.split(' ').collect();
        assert_eq!(&fields[..2], ["1", "0.020000"]);
        assert_eq!(fields.len(), 2 + 6);
        assert!(fields[2..].iter().all(|f| f.contains('.')), "{line}");
    }
}
