//! The scenes `bdmp figures` runs: the paper's Figs. 8-14 and the scenes a reviewer would ask
//! for next, each with the claims its figure makes beyond the ones every scene is checked for.

/// Where a scene comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// One of the paper's figures (Sec. 4).
    Paper,
    /// A scene beyond the paper.
    Beyond,
}

/// A line segment a robot must cross: the mouth of a narrow passage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gate {
    /// Name used in SUMMARY.md.
    pub name: &'static str,
    /// One end, on one obstacle's boundary, m.
    pub from: [f64; 2],
    /// The other end, on the facing obstacle's boundary, m.
    pub to: [f64; 2],
}

/// A claim particular to one figure (the common claims are checked for every scene).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FigureClaim {
    /// Figs. 8, 9: no local minimum: every robot reaches its goal and never stalls for long.
    NoLocalMinimum,
    /// Figs. 8, 9: wall following emerges (see [`super::wall_following`]).
    WallFollowing,
    /// Fig. 10: the first two robots pass some obstacle that both meet on different sides.
    DifferentRoutes,
    /// Fig. 11: no dead-lock: every robot reaches its goal and none stalls for long.
    NoDeadlock,
    /// Fig. 11: every pair of robots keeps a positive clearance.
    PairsKeepClearance,
    /// Fig. 12: when the first two robots pass each other, neither has the other as a
    /// considered obstacle on a collision course.
    PassWithoutRisk,
    /// Fig. 12: every robot crosses every gate.
    ClearsPassages(&'static [Gate]),
    /// Fig. 13: every moving obstacle is avoided with positive clearance.
    MovingObstaclesAvoided,
    /// Fig. 14: the focus robot's first decision turns it right, with `|γ+| > |γ-|`.
    FirstDecisionTurnsRight,
}

/// A claim known to fail in a scene, and why: a finding, reported but not failing the command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExpectedFinding {
    /// The claim id.
    pub claim: &'static str,
    /// Why it fails (one sentence for SUMMARY.md).
    pub why: &'static str,
}

/// One scene of `bdmp figures`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneEntry {
    /// Id: the figure's file stem (`fig08`) or `beyond_...`; also its output folder.
    pub id: &'static str,
    /// Scenario file, relative to the `scenarios/` folder.
    pub file: &'static str,
    /// Paper or beyond.
    pub group: Group,
    /// What the scene shows (one line for SUMMARY.md).
    pub shows: &'static str,
    /// The claims particular to this figure.
    pub figure_claims: &'static [FigureClaim],
    /// Claims known to fail here, documented as findings.
    pub expected_findings: &'static [ExpectedFinding],
}

/// The passages of Fig. 12 (see `scenarios/paper/fig12_narrow_passages.toml`).
pub const FIG12_GATES: &[Gate] =
    &[Gate { name: "G1", from: [2.0, 0.3], to: [2.0, 1.3] }, Gate { name: "G2", from: [6.0, 0.3], to: [6.0, 1.3] }];

/// Why the U entered from its open side traps BDMP: the goal is straight behind the U's
/// bottom, so the goal terms pull the robot into the bottom and no decision of one period ever
/// leads round the U's arms. Since the start rule at rest (README choice 5) the robot no longer
/// comes to rest in the bottom held by a zero-speed emergency: at rest, braking the virtual
/// velocity no longer backs it off, it starts sideways along the bottom, and it slides to and
/// fro along the bottom's face for the rest of the run (no stall of 10 s, no emergency, no
/// collision). A local minimum all the same: the goal is never reached.
const U_TRAP_WHY: &str = "local minimum: the goal is straight behind the U's bottom; the robot slides to and fro \
     along the bottom's face (wall following) for the rest of the run and never leaves the U (no collision, \
     no emergency)";

const U_TRAP_FINDINGS: &[ExpectedFinding] = &[
    ExpectedFinding { claim: "goal_reached", why: U_TRAP_WHY },
    ExpectedFinding { claim: "no_local_minimum", why: U_TRAP_WHY },
];

/// Every scene, in the order `bdmp figures` runs and reports them.
pub const SCENES: &[SceneEntry] = &[
    SceneEntry {
        id: "fig08",
        file: "paper/fig08_u_shape.toml",
        group: Group::Paper,
        shows: "a U of three static obstacles between the start and the goal; the robot goes around it",
        figure_claims: &[FigureClaim::NoLocalMinimum, FigureClaim::WallFollowing],
        expected_findings: &[],
    },
    SceneEntry {
        id: "fig09",
        file: "paper/fig09_v_shape.toml",
        group: Group::Paper,
        shows: "a V-shaped obstacle opening towards the start, the goal behind its apex",
        figure_claims: &[FigureClaim::NoLocalMinimum, FigureClaim::WallFollowing],
        expected_findings: &[],
    },
    SceneEntry {
        id: "fig10",
        file: "paper/fig10_mixed.toml",
        group: Group::Paper,
        shows: "static and moving obstacles; two robots meet the same obstacles and take different routes",
        figure_claims: &[FigureClaim::DifferentRoutes],
        expected_findings: &[],
    },
    SceneEntry {
        id: "fig11",
        file: "paper/fig11_multi_robot.toml",
        group: Group::Paper,
        shows: "four robots crossing each other's paths",
        figure_claims: &[FigureClaim::NoDeadlock, FigureClaim::PairsKeepClearance],
        expected_findings: &[],
    },
    SceneEntry {
        id: "fig12",
        file: "paper/fig12_narrow_passages.toml",
        group: Group::Paper,
        shows:
            "two robots through narrow passages among static obstacles of arbitrary shape, passing each other mid-way",
        figure_claims: &[FigureClaim::PassWithoutRisk, FigureClaim::ClearsPassages(FIG12_GATES)],
        expected_findings: &[],
    },
    SceneEntry {
        id: "fig13",
        file: "paper/fig13_complex.toml",
        group: Group::Paper,
        shows: "two robots, static obstacles and two moving obstacles",
        figure_claims: &[FigureClaim::MovingObstaclesAvoided],
        expected_findings: &[],
    },
    SceneEntry {
        id: "fig14",
        file: "paper/fig14_experiment.toml",
        group: Group::Paper,
        shows: "one robot starting with |γ+| > |γ-| to the obstacle ahead: it turns right",
        figure_claims: &[FigureClaim::FirstDecisionTurnsRight],
        expected_findings: &[],
    },
    SceneEntry {
        id: "beyond_u_trap",
        file: "beyond/u_trap_open_side.toml",
        group: Group::Beyond,
        shows: "a U entered from its open side, the goal straight behind its bottom",
        figure_claims: &[FigureClaim::NoLocalMinimum],
        expected_findings: U_TRAP_FINDINGS,
    },
    SceneEntry {
        id: "beyond_corridor",
        file: "beyond/corridor_oncoming.toml",
        group: Group::Beyond,
        shows: "a corridor with a robot coming the other way",
        figure_claims: &[FigureClaim::NoDeadlock, FigureClaim::PairsKeepClearance],
        expected_findings: &[],
    },
    SceneEntry {
        id: "beyond_circle8",
        file: "beyond/circle_8.toml",
        group: Group::Beyond,
        shows: "eight robots on a circle, each going to the opposite point",
        figure_claims: &[FigureClaim::NoDeadlock, FigureClaim::PairsKeepClearance],
        expected_findings: &[],
    },
];

/// The scene with this id.
pub fn scene(id: &str) -> Option<&'static SceneEntry> {
    SCENES.iter().find(|s| s.id == id)
}
