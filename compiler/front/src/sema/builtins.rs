//! The predefined names: functions, procedures, system variables and motion parameters.
//!
//! Every table here is looked up case-insensitively and only after the program's own
//! declarations: a user declaration shadows a predefined name.

use super::types::TypeId;

/// A predefined function or procedure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Builtin {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan2,
    Sqrt,
    Abs,
    Exp,
    Ln,
    Round,
    Trunc,
    Float,
    Chr,
    Ord,
    OriRs,
    OriXyz,
    OriYxz,
    OriZyx,
    OriZyz,
    OriQuat,
    OriMat,
    OriVang,
    QuatA,
    QuatB,
    QuatC,
    QuatD,
    RotAngle,
    RotAxis,
    VectorN,
    VectorO,
    VectorA,
    AngleX,
    AngleY,
    AngleZ,
    Inv,
    Cross,
    Dot,
    Norm,
    Eof,
    Write,
    Writeln,
    Read,
    Open,
    Close,
}

/// The parameter list of a predefined routine.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signature {
    /// Fixed parameters (by value, INT widens to REAL) and a result.
    Fixed(&'static [TypeId], TypeId),
    /// `ABS`: INT → INT, REAL → REAL.
    Abs,
    /// `INV`: POSE → POSE, ORIENTATION → ORIENTATION.
    Inv,
    /// `WRITE`/`WRITELN`: an optional FILE, then any number of printable values.
    Write,
    /// `READ`: an optional FILE, then variables to read into.
    Read,
    /// `OPEN(VAR f : FILE, name : STRING, mode : STRING)`.
    Open,
    /// `CLOSE(VAR f : FILE)`.
    Close,
    /// `EOF(f : FILE) : BOOL`.
    Eof,
}

const R: TypeId = TypeId::REAL;
const I: TypeId = TypeId::INT;
const O: TypeId = TypeId::ORIENTATION;
const P: TypeId = TypeId::POSITION;

impl Builtin {
    pub const ALL: &'static [Builtin] = &[
        Builtin::Sin,
        Builtin::Cos,
        Builtin::Tan,
        Builtin::Asin,
        Builtin::Acos,
        Builtin::Atan2,
        Builtin::Sqrt,
        Builtin::Abs,
        Builtin::Exp,
        Builtin::Ln,
        Builtin::Round,
        Builtin::Trunc,
        Builtin::Float,
        Builtin::Chr,
        Builtin::Ord,
        Builtin::OriRs,
        Builtin::OriXyz,
        Builtin::OriYxz,
        Builtin::OriZyx,
        Builtin::OriZyz,
        Builtin::OriQuat,
        Builtin::OriMat,
        Builtin::OriVang,
        Builtin::QuatA,
        Builtin::QuatB,
        Builtin::QuatC,
        Builtin::QuatD,
        Builtin::RotAngle,
        Builtin::RotAxis,
        Builtin::VectorN,
        Builtin::VectorO,
        Builtin::VectorA,
        Builtin::AngleX,
        Builtin::AngleY,
        Builtin::AngleZ,
        Builtin::Inv,
        Builtin::Cross,
        Builtin::Dot,
        Builtin::Norm,
        Builtin::Eof,
        Builtin::Write,
        Builtin::Writeln,
        Builtin::Read,
        Builtin::Open,
        Builtin::Close,
    ];

    /// The name as the language spells it.
    pub fn name(self) -> &'static str {
        use Builtin::*;
        match self {
            Sin => "SIN",
            Cos => "COS",
            Tan => "TAN",
            Asin => "ASIN",
            Acos => "ACOS",
            Atan2 => "ATAN2",
            Sqrt => "SQRT",
            Abs => "ABS",
            Exp => "EXP",
            Ln => "LN",
            Round => "ROUND",
            Trunc => "TRUNC",
            Float => "FLOAT",
            Chr => "CHR",
            Ord => "ORD",
            OriRs => "ORIRS",
            OriXyz => "ORIXYZ",
            OriYxz => "ORIYXZ",
            OriZyx => "ORIZYX",
            OriZyz => "ORIZYZ",
            OriQuat => "ORIQUAT",
            OriMat => "ORIMAT",
            OriVang => "ORIVANG",
            QuatA => "QUATA",
            QuatB => "QUATB",
            QuatC => "QUATC",
            QuatD => "QUATD",
            RotAngle => "ROTANGLE",
            RotAxis => "ROTAXIS",
            VectorN => "VECTORN",
            VectorO => "VECTORO",
            VectorA => "VECTORA",
            AngleX => "ANGLEX",
            AngleY => "ANGLEY",
            AngleZ => "ANGLEZ",
            Inv => "INV",
            Cross => "CROSS",
            Dot => "DOT",
            Norm => "NORM",
            Eof => "EOF",
            Write => "WRITE",
            Writeln => "WRITELN",
            Read => "READ",
            Open => "OPEN",
            Close => "CLOSE",
        }
    }

    /// The predefined routine called `name` (case-insensitive).
    pub fn lookup(name: &str) -> Option<Builtin> {
        Builtin::ALL
            .iter()
            .copied()
            .find(|b| b.name().eq_ignore_ascii_case(name))
    }

    /// True for the procedures (called as statements, no value).
    pub fn is_procedure(self) -> bool {
        matches!(
            self,
            Builtin::Write | Builtin::Writeln | Builtin::Read | Builtin::Open | Builtin::Close
        )
    }

    pub fn signature(self) -> Signature {
        use Builtin::*;
        match self {
            Sin | Cos | Tan | Asin | Acos | Sqrt | Exp | Ln => Signature::Fixed(&[R], R),
            Atan2 => Signature::Fixed(&[R, R], R),
            Abs => Signature::Abs,
            Round | Trunc => Signature::Fixed(&[R], I),
            Float => Signature::Fixed(&[I], R),
            Chr => Signature::Fixed(&[I], TypeId::CHAR),
            Ord => Signature::Fixed(&[TypeId::CHAR], I),
            OriRs | OriXyz | OriYxz | OriZyx | OriZyz => Signature::Fixed(&[R, R, R], O),
            OriQuat => Signature::Fixed(&[R, R, R, R], O),
            OriMat => Signature::Fixed(&[P, P, P], O),
            OriVang => Signature::Fixed(&[P, R], O),
            QuatA | QuatB | QuatC | QuatD | RotAngle => Signature::Fixed(&[O], R),
            RotAxis | VectorN | VectorO | VectorA => Signature::Fixed(&[O], P),
            AngleX | AngleY | AngleZ => Signature::Fixed(&[I, O], R),
            Inv => Signature::Inv,
            Cross => Signature::Fixed(&[P, P], P),
            Dot => Signature::Fixed(&[P, P], R),
            Norm => Signature::Fixed(&[P], R),
            Eof => Signature::Eof,
            Write | Writeln => Signature::Write,
            Read => Signature::Read,
            Open => Signature::Open,
            Close => Signature::Close,
        }
    }

    /// A one-line description of the parameters, for help lines.
    pub fn describe(self) -> String {
        let names = |ts: &[TypeId]| -> Vec<&'static str> {
            ts.iter()
                .map(|t| match *t {
                    TypeId::REAL => "REAL",
                    TypeId::INT => "INT",
                    TypeId::CHAR => "CHAR",
                    TypeId::ORIENTATION => "ORIENTATION",
                    TypeId::POSITION => "POSITION",
                    _ => "?",
                })
                .collect()
        };
        match self.signature() {
            Signature::Fixed(ps, _) => format!("{}({})", self.name(), names(ps).join(", ")),
            Signature::Abs => "ABS(INT) or ABS(REAL)".into(),
            Signature::Inv => "INV(POSE) or INV(ORIENTATION)".into(),
            Signature::Write => format!("{}([FILE,] values...)", self.name()),
            Signature::Read => "READ([FILE,] variables...)".into(),
            Signature::Open => "OPEN(FILE, STRING name, STRING mode)".into(),
            Signature::Close => "CLOSE(FILE)".into(),
            Signature::Eof => "EOF(FILE)".into(),
        }
    }
}

/// A predefined system variable: the IR's own type, so the front-end and the IR never
/// keep two lists. The IRL typing rules of each variable are [`SystemVarRules`].
pub use irl_ir::SystemVar;

/// What the type checker needs to know of a system variable beyond its name.
pub trait SystemVarRules: Sized {
    /// The variable of a name, case-insensitively.
    fn lookup(name: &str) -> Option<Self>;
    /// Its IRL type.
    fn ty(self) -> TypeId;
    /// False for the robot's state, which a program reads but never writes.
    fn is_writable(&self) -> bool;
    /// True when a scalar assigned to it applies to every axis.
    fn is_per_axis(&self) -> bool;
}

impl SystemVarRules for SystemVar {
    fn lookup(name: &str) -> Option<SystemVar> {
        SystemVar::ALL
            .into_iter()
            .find(|v| v.name().eq_ignore_ascii_case(name))
    }

    fn ty(self) -> TypeId {
        match self {
            SystemVar::Speed
            | SystemVar::SpeedOri
            | SystemVar::Acc
            | SystemVar::CPtp
            | SystemVar::CCp => TypeId::REAL,
            SystemVar::SpeedPtp | SystemVar::AccPtp => TypeId::AXIS_REALS,
            SystemVar::Tool | SystemVar::Base => TypeId::POSE,
            SystemVar::RobtargetAct => TypeId::ROBTARGET,
            SystemVar::JointAct => TypeId::JOINT,
        }
    }

    fn is_writable(&self) -> bool {
        !self.is_read_only()
    }

    fn is_per_axis(&self) -> bool {
        matches!(self, SystemVar::SpeedPtp | SystemVar::AccPtp)
    }
}

/// The allowed values of a numeric motion parameter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// Greater than zero.
    Positive,
    /// Zero or more.
    NonNegative,
    /// A percentage: more than 0, at most 100.
    Percent,
    /// A percentage: 0 to 100.
    PercentOrZero,
}

impl Range {
    pub fn contains(self, v: f64) -> bool {
        match self {
            Range::Positive => v > 0.0,
            Range::NonNegative => v >= 0.0,
            Range::Percent => v > 0.0 && v <= 100.0,
            Range::PercentOrZero => (0.0..=100.0).contains(&v),
        }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Range::Positive => "greater than 0",
            Range::NonNegative => "0 or more",
            Range::Percent => "more than 0 and at most 100",
            Range::PercentOrZero => "from 0 to 100",
        }
    }
}

/// A motion parameter of `MOVE … WITH name := value`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum MotionParam {
    Speed,
    SpeedOri,
    SpeedPtp,
    Acc,
    AccPtp,
    CPtp,
    CCp,
    Time,
    Tool,
    Base,
}

impl MotionParam {
    pub const ALL: &'static [MotionParam] = &[
        MotionParam::Speed,
        MotionParam::SpeedOri,
        MotionParam::SpeedPtp,
        MotionParam::Acc,
        MotionParam::AccPtp,
        MotionParam::CPtp,
        MotionParam::CCp,
        MotionParam::Time,
        MotionParam::Tool,
        MotionParam::Base,
    ];

    pub fn name(self) -> &'static str {
        match self {
            MotionParam::Speed => "SPEED",
            MotionParam::SpeedOri => "SPEED_ORI",
            MotionParam::SpeedPtp => "SPEED_PTP",
            MotionParam::Acc => "ACC",
            MotionParam::AccPtp => "ACC_PTP",
            MotionParam::CPtp => "C_PTP",
            MotionParam::CCp => "C_CP",
            MotionParam::Time => "TIME",
            MotionParam::Tool => "TOOL",
            MotionParam::Base => "BASE",
        }
    }

    pub fn lookup(name: &str) -> Option<MotionParam> {
        MotionParam::ALL
            .iter()
            .copied()
            .find(|p| p.name().eq_ignore_ascii_case(name))
    }

    /// The value's type (REAL parameters accept INT, the per-axis ones a scalar or an
    /// `ARRAY [1..n] OF REAL`).
    pub fn ty(self) -> TypeId {
        match self {
            MotionParam::Tool | MotionParam::Base => TypeId::POSE,
            MotionParam::SpeedPtp | MotionParam::AccPtp => TypeId::AXIS_REALS,
            _ => TypeId::REAL,
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            MotionParam::Speed => "mm/s",
            MotionParam::SpeedOri => "deg/s",
            MotionParam::SpeedPtp | MotionParam::AccPtp | MotionParam::CPtp => "%",
            MotionParam::Acc => "mm/s²",
            MotionParam::CCp => "mm",
            MotionParam::Time => "s",
            MotionParam::Tool | MotionParam::Base => "frame",
        }
    }

    /// The allowed range of a literal value (None for the frames).
    pub fn range(self) -> Option<Range> {
        match self {
            MotionParam::Speed | MotionParam::SpeedOri | MotionParam::Acc | MotionParam::Time => {
                Some(Range::Positive)
            }
            MotionParam::SpeedPtp | MotionParam::AccPtp => Some(Range::Percent),
            MotionParam::CPtp => Some(Range::PercentOrZero),
            MotionParam::CCp => Some(Range::NonNegative),
            MotionParam::Tool | MotionParam::Base => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookups_are_case_insensitive_and_total() {
        for b in Builtin::ALL {
            assert_eq!(Builtin::lookup(&b.name().to_lowercase()), Some(*b));
        }
        for v in SystemVar::ALL {
            assert_eq!(SystemVar::lookup(&v.name().to_lowercase()), Some(v));
        }
        for p in MotionParam::ALL {
            assert_eq!(MotionParam::lookup(&p.name().to_lowercase()), Some(*p));
        }
        assert_eq!(Builtin::lookup("inc"), None);
    }

    #[test]
    fn read_only_system_variables() {
        assert!(!SystemVar::RobtargetAct.is_writable());
        assert!(!SystemVar::JointAct.is_writable());
        assert!(SystemVar::Speed.is_writable());
        assert_eq!(SystemVar::SpeedPtp.ty(), TypeId::AXIS_REALS);
    }

    #[test]
    fn ranges() {
        assert!(!Range::Percent.contains(0.0));
        assert!(Range::Percent.contains(100.0));
        assert!(!Range::Percent.contains(100.5));
        assert!(Range::PercentOrZero.contains(0.0));
        assert!(!Range::Positive.contains(-1.0));
        assert_eq!(MotionParam::SpeedPtp.unit(), "%");
    }
}
