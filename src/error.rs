//! The one error type of the library.
//!
//! Every variant names the problem and carries enough context (file, line,
//! column, joint) for the message to tell the user what was expected and
//! what to do. The binary maps every one of them to exit code 2, bad input
//! and never a bug, except [`Error::Interrupted`] (130, the convention
//! for Ctrl-C).

use std::path::PathBuf;

/// Everything that can go wrong in `cgda`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said.
        source: std::io::Error,
    },

    /// An input file holds more than the size cap (see
    /// [`crate::input::MAX_INPUT_BYTES`]): most likely a wrong path, such as
    /// a device or a log that never ends.
    #[error(
        "{path}: holds more than {limit_bytes} bytes, the most an input may hold; check that this is the file meant"
    )]
    InputTooLarge {
        /// The file.
        path: PathBuf,
        /// The cap, bytes.
        limit_bytes: u64,
    },

    /// A name that is neither a file nor one of the embedded files
    /// (scenes, tasks) that may be given by name.
    #[error(
        "{name}: no such file ({source}), and no embedded one of that name; the embedded ones are: {available}"
    )]
    NotFileNorEmbedded {
        /// The name given.
        name: String,
        /// The embedded names, comma-separated.
        available: String,
        /// What the operating system said.
        source: std::io::Error,
    },

    /// An output would overwrite one of the run's inputs, or two outputs
    /// are one file. The roles are the caller's names for the files.
    #[error(
        "{output} ({output_role}) is the same file as {other} ({other_role}){}",
        if *other_is_input {
            ", an input: writing it would overwrite that input; choose another output path"
        } else {
            ": two outputs cannot share a file; give each its own path"
        }
    )]
    OutputIsInput {
        /// The output.
        output: PathBuf,
        /// What the output is, in the caller's words.
        output_role: String,
        /// The input, or the other output, it is the same file as.
        other: PathBuf,
        /// What that file is, in the caller's words.
        other_role: String,
        /// Whether `other` is an input (else another output).
        other_is_input: bool,
    },

    /// A data file holds nothing but blank lines or comments.
    #[error(
        "{source_name}: the file is empty; expected a CSV with a header row `t,...` or a YARP dataDumper log"
    )]
    EmptyFile {
        /// The file.
        source_name: String,
    },

    /// A CSV file has a header row and no data.
    #[error(
        "{source_name}: only a header row, no samples; expected at least one data line after line 1"
    )]
    HeaderOnly {
        /// The file.
        source_name: String,
    },

    /// The header row is not what a time series needs.
    #[error("{source_name}: line {line}: {message}")]
    BadHeader {
        /// The file.
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong and what was expected.
        message: String,
    },

    /// A row does not have as many fields as the header (or the first row).
    #[error(
        "{source_name}: line {line}: {found} fields, expected {expected} like the {reference}; every row needs the same number of fields"
    )]
    RaggedRow {
        /// The file.
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// Fields expected.
        expected: usize,
        /// Fields found.
        found: usize,
        /// What set the expectation ("header" or "first line").
        reference: &'static str,
    },

    /// A cell is not a number.
    #[error("{source_name}: line {line}, column `{column}`: `{value}` is not a number")]
    NotANumber {
        /// The file.
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// The column's name.
        column: String,
        /// The offending text.
        value: String,
    },

    /// A cell is NaN or infinite.
    #[error(
        "{source_name}: line {line}, column `{column}`: {value} is not finite; NaN and infinity are not valid samples (drop or interpolate them first)"
    )]
    NonFinite {
        /// The file.
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// The column's name.
        column: String,
        /// The offending value.
        value: f64,
    },

    /// Sample times must increase strictly.
    #[error(
        "{source_name}: line {line}: time {found} s does not follow {previous} s; sample times must be strictly increasing"
    )]
    TimeNotIncreasing {
        /// The file.
        source_name: String,
        /// 1-based line number.
        line: usize,
        /// The time on the line before.
        previous: f64,
        /// The time on this line.
        found: f64,
    },

    /// Two columns share a name.
    #[error("{source_name}: column `{name}` appears more than once; column names must be unique")]
    DuplicateColumn {
        /// The file.
        source_name: String,
        /// The repeated name.
        name: String,
    },

    /// A column was selected that the series does not have.
    #[error("{source_name}: no column `{name}`; available: {available}")]
    UnknownColumn {
        /// The file.
        source_name: String,
        /// The requested name or index.
        name: String,
        /// The columns there are, comma-separated.
        available: String,
    },

    /// Two things that must have the same length do not.
    #[error("{what}: expected {expected}, found {found}")]
    LengthMismatch {
        /// What was being compared.
        what: String,
        /// The expected length.
        expected: usize,
        /// The length found.
        found: usize,
    },

    /// A URDF could not be parsed.
    #[error("{source_name}: not a valid URDF: {message}")]
    MalformedUrdf {
        /// The file.
        source_name: String,
        /// What the parser said.
        message: String,
    },

    /// A link name is not in the model.
    #[error("{source_name}: no link `{link}`; links in this model: {available}")]
    UnknownLink {
        /// The file.
        source_name: String,
        /// The requested link.
        link: String,
        /// The links there are.
        available: String,
    },

    /// The tip is not below the base in the kinematic tree.
    #[error(
        "{source_name}: no path from base link `{base}` down to tip link `{tip}`; the base must be an ancestor of the tip (the tip's ancestors are: {ancestors})"
    )]
    NoPath {
        /// The file.
        source_name: String,
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
        /// The tip's ancestors, nearest first.
        ancestors: String,
    },

    /// A moving joint's axis has zero length.
    #[error(
        "{source_name}: joint `{joint}` has a zero-length axis; give a non-zero `<axis xyz=\"...\"/>`"
    )]
    ZeroAxis {
        /// The file.
        source_name: String,
        /// The joint.
        joint: String,
    },

    /// A joint type the serial-chain model cannot represent.
    #[error(
        "{source_name}: joint `{joint}` is of type `{kind}`; only revolute, continuous, prismatic and fixed joints are supported in a chain"
    )]
    UnsupportedJoint {
        /// The file.
        source_name: String,
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: String,
    },

    /// A joint name is not in the chain.
    #[error("{context}: no joint `{name}` in the chain; its joints are: {available}")]
    UnknownJoint {
        /// Where the name was found.
        context: String,
        /// The requested joint.
        name: String,
        /// The chain's joints.
        available: String,
    },

    /// A file names a joint that the chain it is read against lacks: the
    /// message says which chain (robot, base, tip) was used.
    #[error("{context}: no joint `{name}` in the chain of {chain}; its joints are: {available}")]
    NotInChain {
        /// Where the name was found (the file).
        context: String,
        /// The requested joint.
        name: String,
        /// The chain's joints.
        available: String,
        /// The chain it was looked up in.
        chain: Box<ChainName>,
    },

    /// A robot preset name is not one of the embedded robots.
    #[error(
        "no embedded robot `{name}`; the presets are: {available} (for a URDF file, give its path as the model)"
    )]
    UnknownPreset {
        /// The requested name.
        name: String,
        /// The presets there are.
        available: String,
    },

    /// A joint value is outside its limits.
    #[error("joint `{joint}` at {value} is outside its limits [{lower}, {upper}]")]
    OutOfLimits {
        /// The joint.
        joint: String,
        /// The value.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },

    /// A stage was given no input at all.
    #[error("no {what} given; {hint}")]
    NoInput {
        /// What was missing.
        what: &'static str,
        /// What to pass.
        hint: &'static str,
    },

    /// A repetition is too short to rescale.
    #[error(
        "{source_name}: {found} sample(s); a repetition needs at least 2 samples spanning a positive duration"
    )]
    TooFewSamples {
        /// The file.
        source_name: String,
        /// Samples found.
        found: usize,
    },

    /// Two inputs that must share their feature columns do not.
    #[error(
        "{source_name}: columns {found} differ from {expected} in {reference}; every repetition needs the same feature columns (pick them by name)"
    )]
    ColumnMismatch {
        /// The file that differs.
        source_name: String,
        /// Its columns.
        found: String,
        /// The expected columns.
        expected: String,
        /// Where the expectation came from.
        reference: String,
    },

    /// A temporal interval received no sample.
    #[error(
        "temporal interval {index} of {count} (rescaled time [{start:.4}, {end:.4}), about {seconds:.3} s long) holds no sample; use a larger interval (now {interval} s) or denser recordings"
    )]
    EmptyInterval {
        /// 0-based interval index.
        index: usize,
        /// Number of intervals.
        count: usize,
        /// Start in rescaled time.
        start: f64,
        /// End in rescaled time.
        end: f64,
        /// Interval length in seconds.
        seconds: f64,
        /// The interval option.
        interval: f64,
    },

    /// A linear system could not be solved.
    #[error("{what}: the linear system is singular")]
    SingularSystem {
        /// Which system.
        what: String,
    },

    /// A recorded joint value is outside its joint's limits.
    #[error(
        "{source_name}: sample {sample} (t = {time} s): joint `{joint}` at {value:.6} rad is outside its limits [{lower:.6}, {upper:.6}]; check the units (a log in degrees?) or allow values beyond the limits"
    )]
    BeyondLimits {
        /// The file.
        source_name: String,
        /// 1-based sample number.
        sample: usize,
        /// Its time, seconds.
        time: f64,
        /// The joint.
        joint: String,
        /// The value, radians.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },

    /// A primitive sequence leaves the joint limits.
    #[error(
        "infeasible: primitive {primitive} (position {position} in the sequence) takes joint `{joint}` to {value:.6} at its sample {sample}, outside its limits [{lower:.6}, {upper:.6}]"
    )]
    Infeasible {
        /// 0-based position in the sequence.
        position: usize,
        /// The primitive id.
        primitive: usize,
        /// The joint.
        joint: String,
        /// The sample within the primitive (1-based).
        sample: usize,
        /// The value it would take.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },

    /// A search tree is larger than the node budget.
    #[error(
        "the search tree has {nodes} nodes per point ({primitives} primitives to depth {depth}), over the budget of {max_nodes}; at the measured rate that is about {seconds:.0} s per point; lower the depth, use fewer primitives, or raise the node budget"
    )]
    BudgetExceeded {
        /// Σ n^k for k = 1..d.
        nodes: u64,
        /// Primitives n.
        primitives: usize,
        /// Depth d.
        depth: usize,
        /// The budget.
        max_nodes: u64,
        /// Estimated seconds per point.
        seconds: f64,
    },

    /// The search was interrupted (Ctrl-C).
    #[error(
        "interrupted at point {point} of {points}, depth {depth}, with {met} points met so far; nothing was written"
    )]
    Interrupted {
        /// 1-based point.
        point: usize,
        /// Points in all.
        points: usize,
        /// Depth being searched.
        depth: usize,
        /// Points met before.
        met: usize,
    },

    /// Ctrl-C came before a set of outputs was written: none was.
    #[error(
        "interrupted before writing: none of the {files} output file(s) was written or changed"
    )]
    WriteInterrupted {
        /// The files the batch held.
        files: usize,
    },

    /// A parameter of a library call is out of its valid range.
    #[error("{field}: {message}")]
    InvalidParameter {
        /// Which parameter.
        field: Field,
        /// What was expected and what was given; names no command-line flag.
        message: String,
    },

    /// No search engine has this name.
    #[error("no search engine `{name}`; available: {available}")]
    UnknownEngine {
        /// The requested name.
        name: String,
        /// The registered engines' names, comma-separated.
        available: String,
    },

    /// A user-supplied value is out of its valid range.
    #[error("{name}: {message}")]
    InvalidValue {
        /// The option or field.
        name: String,
        /// What was expected.
        message: String,
    },

    /// An output format's encoder failed (an MCAP writer).
    #[error("could not encode {what}: {message}")]
    Encode {
        /// What was being encoded.
        what: String,
        /// What the encoder said.
        message: String,
    },

    /// A sweep's results file holds rows of another grid.
    #[error(
        "{path}: holds {found}, but expected {expected}: it was written for another grid (or the grid or the files it names changed since)"
    )]
    GridMismatch {
        /// The results file.
        path: PathBuf,
        /// What it holds.
        found: String,
        /// What the grid (or the first part) has.
        expected: String,
    },

    /// Merged sweep parts do not hold every run of their grid.
    #[error(
        "{missing_count} of the grid's {runs} runs are in no part: {missing}; run (or resume) the shards that hold them, then merge again"
    )]
    MissingRuns {
        /// Runs of the grid.
        runs: usize,
        /// Runs missing.
        missing_count: usize,
        /// Their ids, as ranges (`3, 7-9`).
        missing: String,
    },

    /// Two sweep parts hold different rows for one run.
    #[error(
        "run {run} is in {parts} with different results (column `{column}`: {values}): the parts were not computed alike; rerun the run's shard"
    )]
    ConflictingRows {
        /// The run id.
        run: usize,
        /// The two files holding it: "a.csv and b.csv".
        parts: String,
        /// The first column that differs.
        column: String,
        /// Its two values: "`15` and `16`".
        values: String,
    },

    /// A primitive sequence takes the arm into an obstacle.
    #[error(
        "infeasible: primitive {primitive} (position {position} in the sequence) puts the {part} {depth_mm:.1} mm into obstacle `{obstacle}` at its sample {sample}, deeper than the scene's margin of {margin_mm:.1} mm",
        depth_mm = depth * 1000.0,
        margin_mm = margin * 1000.0
    )]
    Collision {
        /// 0-based position in the sequence.
        position: usize,
        /// The primitive id.
        primitive: usize,
        /// The sample within the primitive (1-based).
        sample: usize,
        /// The part of the arm (`tool point`, `link A → B`).
        part: String,
        /// The obstacle's name.
        obstacle: String,
        /// How deep, metres.
        depth: f64,
        /// The scene's margin, metres.
        margin: f64,
    },

    /// A query has every feature column of none of the actions it is to be
    /// recognized among.
    #[error(
        "{source_name}: columns {found} do not include every feature of any action ({actions}); give actions whose feature columns the query has (pick the query's columns by name, or name a YARP log's columns)"
    )]
    NoCommonFeatures {
        /// The query's source.
        source_name: String,
        /// Its columns.
        found: String,
        /// Each action with its feature columns.
        actions: String,
    },

    /// A URDF's mesh file was found in none of the places its name can
    /// resolve to.
    #[error(
        "link `{link}`: mesh `{filename}` not found; tried {tried}. Give the folder that holds its package in the package search path (or ROS_PACKAGE_PATH)"
    )]
    MissingMesh {
        /// The link whose `<collision>` names it.
        link: String,
        /// The `filename` as the URDF writes it.
        filename: String,
        /// Every path tried, comma-separated.
        tried: String,
    },

    /// A mesh file that cannot be read as a mesh.
    #[error("{path}: {message}")]
    BadMesh {
        /// The file.
        path: PathBuf,
        /// What is wrong and what to do.
        message: String,
    },

    /// A column states another unit of the same quantity than the one
    /// expected (`x_m` where `x_mm` is wanted): converting on read fixes it.
    #[error(
        "{source_name}: column `{found}` is in {} where {reference} has `{expected}` ({unit}); convert it on read to {unit} (the column becomes `{expected}`, its values scaled)",
        crate::series::unit(.found).map_or("another unit", |(_, u)| u)
    )]
    UnitMismatch {
        /// The file that differs.
        source_name: String,
        /// Its column (its name's suffix states its unit).
        found: String,
        /// The column expected.
        expected: String,
        /// The unit expected, to convert to.
        unit: &'static str,
        /// Where the expectation came from.
        reference: String,
    },

    // Issue 33: one writer per sweep output.
    /// Another process is writing this sweep's results (it holds their
    /// lock).
    #[error(
        "{path}: another sweep is writing it (it holds the lock {lock}); wait for that sweep to end, or write to another file"
    )]
    OutputLocked {
        /// The results file.
        path: PathBuf,
        /// Its lock file.
        lock: PathBuf,
    },
    // Issue 30: one search pipeline, and solutions that re-open their inputs.
    /// A file a solution records reads differently now than when it was
    /// searched.
    #[error(
        "the {what} {name} changed since the solution was written (digest {recorded}, now {now}); search again with it, or name the inputs to use instead"
    )]
    InputChanged {
        /// What the input is (`task`, `scene`, `library`, `scene's URDF`,
        /// `scene's mesh`).
        what: String,
        /// Its path, or its embedded name.
        name: String,
        /// The digest the solution records.
        recorded: String,
        /// The digest of what is read now.
        now: String,
    },
    /// A reference without the scene's feature columns: often a YARP log
    /// generalized without naming its columns (`v0`, `v1`, …).
    #[error(
        "{source_name}: the reference's columns {found} are not the scene's features {expected}; a YARP log's columns are v0, v1, … until they are named where it is generalized"
    )]
    ReferenceColumns {
        /// The reference.
        source_name: String,
        /// Its columns.
        found: String,
        /// The scene's feature columns.
        expected: String,
    },
    // Issue 31: several guided recordings, one library.
    /// A guided recording that cannot share a library with the first one
    /// given: other joints, or another rate.
    #[error(
        "{source_name}: {differs}; the recordings of one library move the same joints at the same rate"
    )]
    RecordingsDisagree {
        /// The recording at fault.
        source_name: String,
        /// The first recording, which the others are held to.
        first: String,
        /// How it differs, and what to do (it names `first`).
        differs: String,
    },
    // Issue 28: selectable joint-limit sets.
    /// A scene selects a joint-limit set its robot does not have.
    #[error("{key} = \"{name}\": no such joint-limit set in {file}; the sets are {available}")]
    UnknownLimitSet {
        /// The file that lists the sets (a preset's, or the URDF).
        file: String,
        /// Where the set was asked for (`scene: [robot] limits`).
        key: String,
        /// The set asked for.
        name: String,
        /// The sets there are, comma-separated.
        available: String,
    },
    /// Ctrl-C came while a path was being timed.
    #[error("interrupted while timing the path; nothing was written")]
    TimingInterrupted,
    /// No export format has this name.
    #[error("no export format `{name}`; available: {available}")]
    UnknownFormat {
        /// The requested name.
        name: String,
        /// The registered formats' names, comma-separated.
        available: String,
    },
}

/// A user parameter of the library, as named in [`Error::InvalidParameter`].
///
/// Its [`Display`](std::fmt::Display) gives the name in plain words; a
/// front end maps each variant to its own spelling (a command-line flag, a
/// keyword argument).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Field {
    /// The search's acceptance threshold ε.
    Epsilon,
    /// The search's maximum depth d.
    Depth,
    /// The number of points K the reference is cut into.
    Points,
    /// The search's node budget per point.
    MaxNodes,
    /// The search's time limit per point.
    TimeLimit,
    /// The number of worker threads.
    Threads,
    /// The search engine.
    Engine,
    /// The actions a search chooses from (a library's primitives).
    Actions,
    /// The primitive duration τ.
    Tau,
    /// The primitive discrepancy threshold ξ.
    Xi,
    /// The wanted number of primitives.
    Count,
    /// The generalization's temporal interval.
    Interval,
    /// The number of samples of a generalized trajectory.
    Samples,
    /// The duration of a guided trajectory.
    Duration,
    /// A sample rate.
    Rate,
    /// The number of values of a sweep.
    Steps,
    /// The number of synthetic repetitions.
    Repetitions,
    /// The noise of synthetic demonstrations.
    Noise,
    /// A primitive sequence.
    Sequence,
    /// Column names.
    Names,
    /// The tip link of a chain.
    Tip,
    /// A set of joints.
    Joints,
    /// A joint acceleration limit.
    Acceleration,
    /// A joint speed limit.
    Velocity,
    /// The units columns are converted to on read.
    Units,
    /// The stillness threshold of idle trimming.
    IdleThreshold,
    /// The search's corridor around the reference between points.
    Corridor,
    /// The Sakoe–Chiba band of a DTW.
    Window,
    /// The lateness a search with time in it tolerates at a point.
    LateTolerance,
    // Issue 30: the run's request, every value checked where it is resolved.
    /// The candidates a look-ahead engine tries per point.
    Candidates,
    /// The partial solutions a beam engine keeps.
    Width,
    /// The scene a run is in.
    Scene,
    // Issue 31: what a library can reach before a search.
    /// The bin a reach walk merges configurations in.
    ReachBin,
    /// The rows an export keeps (every N-th).
    Every,
    /// An exported goal's position tolerance at the end.
    GoalTolerance,
    /// An exported goal's time tolerance at the end.
    GoalTimeTolerance,
}

impl Field {
    /// Every field, in declaration order.
    pub const ALL: &'static [Self] = &[
        Self::Epsilon,
        Self::Depth,
        Self::Points,
        Self::MaxNodes,
        Self::TimeLimit,
        Self::Threads,
        Self::Engine,
        Self::Actions,
        Self::Tau,
        Self::Xi,
        Self::Count,
        Self::Interval,
        Self::Samples,
        Self::Duration,
        Self::Rate,
        Self::Steps,
        Self::Repetitions,
        Self::Noise,
        Self::Sequence,
        Self::Names,
        Self::Tip,
        Self::Joints,
        Self::Acceleration,
        Self::Velocity,
        Self::Units,
        Self::IdleThreshold,
        Self::Corridor,
        Self::Window,
        Self::LateTolerance,
        Self::Candidates,
        Self::Width,
        Self::Scene,
        Self::ReachBin,
        Self::Every,
        Self::GoalTolerance,
        Self::GoalTimeTolerance,
    ];
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Epsilon => "epsilon (ε)",
            Self::Depth => "depth (d)",
            Self::Points => "number of points (K)",
            Self::MaxNodes => "node budget",
            Self::TimeLimit => "time limit",
            Self::Threads => "number of threads",
            Self::Engine => "search engine",
            Self::Actions => "actions (primitives)",
            Self::Tau => "primitive duration (τ)",
            Self::Xi => "discrepancy threshold (ξ)",
            Self::Count => "number of primitives",
            Self::Interval => "temporal interval",
            Self::Samples => "number of samples",
            Self::Duration => "duration",
            Self::Rate => "sample rate",
            Self::Steps => "number of sweep values",
            Self::Repetitions => "number of repetitions",
            Self::Noise => "noise",
            Self::Sequence => "primitive sequence",
            Self::Names => "column names",
            Self::Tip => "tip link",
            Self::Joints => "joints",
            Self::Acceleration => "acceleration limit",
            Self::Velocity => "speed limit",
            Self::Units => "units",
            Self::IdleThreshold => "idle threshold",
            Self::Corridor => "corridor",
            Self::Window => "DTW window",
            Self::LateTolerance => "late tolerance",
            Self::Candidates => "candidates per point",
            Self::Width => "beam width",
            Self::Scene => "scene",
            Self::ReachBin => "reach bin",
            Self::Every => "rows kept",
            Self::GoalTolerance => "goal tolerance",
            Self::GoalTimeTolerance => "goal time tolerance",
        })
    }
}

impl Error {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }
}

/// Which chain of which robot: how [`Error::NotInChain`] names it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChainName {
    /// The robot's name (a preset's URDF or a URDF file's `<robot name>`).
    pub robot: String,
    /// The base link.
    pub base: String,
    /// The tip link.
    pub tip: String,
}

impl std::fmt::Display for ChainName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "robot `{}` from `{}` to `{}`",
            self.robot, self.base, self.tip
        )
    }
}

/// `Result` with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;
