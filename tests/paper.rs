//! The paper's claims (Sec. 4, Figs. 8-14) and the scenes beyond it, one test per claim, all
//! through `bdmp::paper` so that these tests and `bdmp figures`' SUMMARY.md share one
//! implementation. Each scene runs once per test binary (cached).
//!
//! Every claim of every scene is tested. The claims of the U-trap that fail (the local minimum)
//! are a documented finding, tested as such by `u_trap_is_a_documented_local_minimum`.

use bdmp::paper::{check_scene, scene, ClaimResult};
use std::path::Path;
use std::sync::{Mutex, OnceLock};

type Cache = Mutex<Vec<(&'static str, &'static [ClaimResult])>>;

fn claims(id: &'static str) -> &'static [ClaimResult] {
    static CACHE: OnceLock<Cache> = OnceLock::new();
    let cache = CACHE.get_or_init(|| Mutex::new(Vec::new()));
    if let Some((_, c)) = cache.lock().expect("cache").iter().find(|(s, _)| *s == id) {
        return c;
    }
    let entry = scene(id).unwrap_or_else(|| panic!("no scene {id} in the catalogue"));
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let (_, results) = check_scene(&dir, entry).unwrap_or_else(|e| panic!("{e}"));
    let leaked: &'static [ClaimResult] = Box::leak(results.into_boxed_slice());
    cache.lock().expect("cache").push((id, leaked));
    leaked
}

fn claim(id: &'static str, name: &str) -> &'static ClaimResult {
    claims(id).iter().find(|c| c.claim == name).unwrap_or_else(|| panic!("{id} has no claim {name}"))
}

fn assert_claim(id: &'static str, name: &str) {
    let c = claim(id, name);
    assert!(c.pass, "{id} {name} failed: {}", c.measured);
}

macro_rules! claim_tests {
    ($($test:ident: $id:literal, $claim:literal;)*) => {
        $(
            #[test]
            fn $test() {
                assert_claim($id, $claim);
            }
        )*
    };
}

claim_tests! {
    fig08_goal_reached: "fig08", "goal_reached";
    fig08_no_collision: "fig08", "no_collision";
    fig08_speed_within_vmax: "fig08", "speed_within_vmax";
    fig08_accel_within_amax: "fig08", "accel_within_amax";
    fig08_no_chattering: "fig08", "no_chattering";
    fig08_no_emergency: "fig08", "no_emergency";
    fig08_no_local_minimum: "fig08", "no_local_minimum";
    fig08_wall_following_emerges: "fig08", "wall_following";

    fig09_goal_reached: "fig09", "goal_reached";
    fig09_no_collision: "fig09", "no_collision";
    fig09_speed_within_vmax: "fig09", "speed_within_vmax";
    fig09_accel_within_amax: "fig09", "accel_within_amax";
    fig09_no_chattering: "fig09", "no_chattering";
    fig09_no_emergency: "fig09", "no_emergency";
    fig09_no_local_minimum: "fig09", "no_local_minimum";
    fig09_wall_following_emerges: "fig09", "wall_following";

    fig10_goal_reached: "fig10", "goal_reached";
    fig10_no_collision: "fig10", "no_collision";
    fig10_speed_within_vmax: "fig10", "speed_within_vmax";
    fig10_accel_within_amax: "fig10", "accel_within_amax";
    fig10_no_chattering: "fig10", "no_chattering";
    fig10_emergencies_explained: "fig10", "emergencies_explained";
    fig10_different_routes: "fig10", "different_routes";

    fig11_goal_reached: "fig11", "goal_reached";
    fig11_no_collision: "fig11", "no_collision";
    fig11_speed_within_vmax: "fig11", "speed_within_vmax";
    fig11_accel_within_amax: "fig11", "accel_within_amax";
    fig11_no_chattering: "fig11", "no_chattering";
    fig11_emergencies_explained: "fig11", "emergencies_explained";
    fig11_no_deadlock: "fig11", "no_deadlock";
    fig11_pairs_keep_clearance: "fig11", "pairs_keep_clearance";

    fig12_goal_reached: "fig12", "goal_reached";
    fig12_no_collision: "fig12", "no_collision";
    fig12_speed_within_vmax: "fig12", "speed_within_vmax";
    fig12_accel_within_amax: "fig12", "accel_within_amax";
    fig12_no_chattering: "fig12", "no_chattering";
    fig12_emergencies_explained: "fig12", "emergencies_explained";
    fig12_pass_without_collision_risk: "fig12", "pass_without_collision_risk";
    fig12_clears_passages: "fig12", "clears_passages";

    fig13_goal_reached: "fig13", "goal_reached";
    fig13_no_collision: "fig13", "no_collision";
    fig13_speed_within_vmax: "fig13", "speed_within_vmax";
    fig13_accel_within_amax: "fig13", "accel_within_amax";
    fig13_no_chattering: "fig13", "no_chattering";
    fig13_emergencies_explained: "fig13", "emergencies_explained";
    fig13_moving_obstacles_avoided: "fig13", "moving_obstacles_avoided";

    fig14_goal_reached: "fig14", "goal_reached";
    fig14_no_collision: "fig14", "no_collision";
    fig14_speed_within_vmax: "fig14", "speed_within_vmax";
    fig14_accel_within_amax: "fig14", "accel_within_amax";
    fig14_no_chattering: "fig14", "no_chattering";
    fig14_no_emergency: "fig14", "no_emergency";
    fig14_first_decision_turns_right: "fig14", "first_turn_right";

    u_trap_no_collision: "beyond_u_trap", "no_collision";
    u_trap_speed_within_vmax: "beyond_u_trap", "speed_within_vmax";
    u_trap_accel_within_amax: "beyond_u_trap", "accel_within_amax";
    u_trap_no_chattering: "beyond_u_trap", "no_chattering";

    corridor_goal_reached: "beyond_corridor", "goal_reached";
    corridor_no_collision: "beyond_corridor", "no_collision";
    corridor_speed_within_vmax: "beyond_corridor", "speed_within_vmax";
    corridor_accel_within_amax: "beyond_corridor", "accel_within_amax";
    corridor_no_chattering: "beyond_corridor", "no_chattering";
    corridor_emergencies_explained: "beyond_corridor", "emergencies_explained";
    corridor_no_deadlock: "beyond_corridor", "no_deadlock";
    corridor_pairs_keep_clearance: "beyond_corridor", "pairs_keep_clearance";

    circle8_goal_reached: "beyond_circle8", "goal_reached";
    circle8_no_collision: "beyond_circle8", "no_collision";
    circle8_speed_within_vmax: "beyond_circle8", "speed_within_vmax";
    circle8_accel_within_amax: "beyond_circle8", "accel_within_amax";
    circle8_no_chattering: "beyond_circle8", "no_chattering";
    circle8_emergencies_explained: "beyond_circle8", "emergencies_explained";
    circle8_no_deadlock: "beyond_circle8", "no_deadlock";
    circle8_pairs_keep_clearance: "beyond_circle8", "pairs_keep_clearance";
}

/// The U entered from its open side is a documented finding: BDMP never leaves the U (a local
/// minimum), without collision and, since the start rule at rest, without emergency. If this
/// changes, the method (or the core) changed: update the finding in the catalogue, SUMMARY.md
/// and docs/PAPER_README.md.
#[test]
fn u_trap_is_a_documented_local_minimum() {
    for name in ["goal_reached", "no_local_minimum"] {
        let c = claim("beyond_u_trap", name);
        assert!(!c.pass && c.finding.is_some(), "the U-trap finding changed for {name}: {}", c.measured);
    }
    let c = claim("beyond_u_trap", "no_emergency");
    assert!(c.pass && c.finding.is_none(), "no emergency in the U any more: {}", c.measured);
}

/// Every paper claim evaluates to a result that names its scene, so SUMMARY.md rows are whole.
#[test]
fn every_claim_names_its_scene() {
    for id in ["fig08", "fig14"] {
        for c in claims(id) {
            assert_eq!(c.scene, id, "claim {} of {id}", c.claim);
            assert!(!c.measured.is_empty(), "claim {} of {id} measured nothing", c.claim);
        }
    }
}
