//! The baseline planners (ORCA, DWA, APF) on the shipped scenes, through the same simulator,
//! sensing and limits as BDMP: what each does, measured (the README's baseline table).

use bdmp::model::PlannerKind;
use bdmp::scenario::{load_file, Scenario};
use bdmp::sim::{Metrics, Simulation};
use std::path::Path;

fn scenario(file: &str, kind: PlannerKind) -> Scenario {
    let mut s = load_file(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios").join(file))
        .unwrap_or_else(|e| panic!("{e}"));
    s.planner.kind = kind;
    s
}

fn run(s: &Scenario) -> (Metrics, Vec<Vec<PlannerKind>>) {
    let mut sim = Simulation::new(s);
    let mut planners = Vec::new();
    while !sim.is_done() {
        let out = sim.step_period().expect("finite states");
        planners.push(out.decisions.iter().map(|d| d.record.planner).collect());
    }
    (sim.metrics(), planners)
}

fn clean_and_home(m: &Metrics, what: &str) {
    for r in &m.robots {
        assert!(r.contact.is_none() && r.collisions == 0, "{what}: {} touched something: {:?}", r.name, r.contact);
        assert!(r.reached_goal, "{what}: {} at its goal ({:.2} m off)", r.name, r.final_distance_to_goal_m);
        assert!(r.max_speed_mps <= 0.5 * (1.0 + 1e-9), "{what}: |v| {} within Vmax", r.max_speed_mps);
        assert!(r.max_accel_mps2 <= 0.5 * 1.01, "{what}: |a| {} within amax", r.max_accel_mps2);
    }
}

#[test]
fn orca_passes_head_on_and_the_four_crossing_robots_but_freezes_on_a_ring() {
    clean_and_home(&run(&scenario("head_on.toml", PlannerKind::Orca)).0, "ORCA head_on");
    clean_and_home(&run(&scenario("paper/fig11_multi_robot.toml", PlannerKind::Orca)).0, "ORCA fig11");
    // The symmetric dead-lock ORCA is known for (RVO2 freezes on rings too): 16 robots two
    // diameters apart all stop short of the centre, none touching.
    let (m, _) = run(&scenario("crowd/ring_16_s2.toml", PlannerKind::Orca));
    assert_eq!(m.robots.iter().filter(|r| r.reached_goal).count(), 0, "ORCA freezes on the ring");
    assert!(m.robots.iter().all(|r| r.contact.is_none()), "frozen, not crashed");
}

#[test]
fn dwa_goes_around_a_disc_and_out_of_the_u_without_touching() {
    clean_and_home(&run(&scenario("single_disc.toml", PlannerKind::Dwa)).0, "DWA single_disc");
    clean_and_home(&run(&scenario("paper/fig08_u_shape.toml", PlannerKind::Dwa)).0, "DWA fig08");
}

#[test]
fn apf_passes_a_disc_but_is_caught_in_the_u() {
    clean_and_home(&run(&scenario("single_disc.toml", PlannerKind::Apf)).0, "APF single_disc");
    // The local minimum of a potential field in a U (Khatib's known failure): it stays inside.
    let (m, _) = run(&scenario("paper/fig08_u_shape.toml", PlannerKind::Apf));
    assert!(!m.robots[0].reached_goal && m.robots[0].contact.is_none(), "caught, untouched: {:?}", m.robots[0]);
}

#[test]
fn a_mixed_team_plans_each_robot_with_its_own_planner() {
    let mut s = scenario("head_on.toml", PlannerKind::Bdmp);
    s.robots[1].planner = Some(PlannerKind::Orca);
    let (m, planners) = run(&s);
    assert!(planners.iter().all(|p| p == &vec![PlannerKind::Bdmp, PlannerKind::Orca]), "R1 BDMP, R2 ORCA every period");
    assert!(m.robots.iter().all(|r| r.contact.is_none()), "they pass without touching");
}
