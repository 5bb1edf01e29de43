//! Crowd scenes (`scenarios/crowd/`) and contacts: the simulator never lets a body into another
//! (`[sim] on_contact`), and BDMP gets every robot of these scenes to its goal without one.

use bdmp::scenario::{load_file, parse_str, Scenario};
use bdmp::sim::{Metrics, Simulation};
use std::path::Path;

fn crowd(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/crowd").join(format!("{name}.toml"));
    load_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn run(s: &Scenario) -> (Metrics, Simulation) {
    let mut sim = Simulation::new(s);
    while !sim.is_done() {
        sim.step_period().expect("the scene runs with finite states");
    }
    (sim.metrics(), sim)
}

/// No contact, no robot halted, every robot at its goal at the end, within the duration.
fn assert_safe_and_arrived(name: &str) {
    let s = crowd(name);
    let (m, sim) = run(&s);
    for (i, r) in m.robots.iter().enumerate() {
        assert!(r.contact.is_none(), "{name}: {} touched {:?}", r.name, r.contact);
        assert!(!sim.is_halted(i), "{name}: {} halted", r.name);
        assert_eq!(r.collisions, 0, "{name}: {}", r.name);
        assert!(r.min_clearance_m.is_none_or(|c| c > 0.0), "{name}: {} clearance {:?}", r.name, r.min_clearance_m);
        assert!(
            r.reached_goal && r.final_distance_to_goal_m <= s.goal_tolerance_m,
            "{name}: {} ends {:.2} m from its goal after {} s",
            r.name,
            r.final_distance_to_goal_m,
            m.sim_time_s
        );
    }
    assert!(m.sim_time_s < s.duration_s, "{name}: every robot at its goal before the end");
}

/// One test per crowd scene: each must end clean and complete.
macro_rules! crowd_scenes {
    ($($test:ident: $name:literal;)*) => {
        $(
            #[test]
            fn $test() {
                assert_safe_and_arrived($name);
            }
        )*
    };
}

crowd_scenes! {
    ring_of_8_at_1p5_diameters: "ring_8_s1p5";
    ring_of_8_at_2_diameters: "ring_8_s2";
    ring_of_8_at_3_diameters: "ring_8_s3";
    ring_of_16_at_1p5_diameters: "ring_16_s1p5";
    ring_of_16_at_2_diameters: "ring_16_s2";
    ring_of_16_at_3_diameters: "ring_16_s3";
    ring_of_32_at_1p5_diameters: "ring_32_s1p5";
    ring_of_32_at_2_diameters: "ring_32_s2";
    ring_of_32_at_3_diameters: "ring_32_s3";
    ring_of_64_at_1p5_diameters: "ring_64_s1p5";
    ring_of_64_at_2_diameters: "ring_64_s2";
    ring_of_64_at_3_diameters: "ring_64_s3";
    four_groups_of_9_between_four_blocks: "blocks_4x9";
    four_groups_of_16_between_four_blocks: "blocks_4x16";
    ten_robots_through_a_gap_of_3_diameters: "bottleneck_gap3";
    ten_robots_through_a_gap_of_5_diameters: "bottleneck_gap5";
    a_robot_crosses_a_stream_of_five_movers: "stream_crossing";
}

#[test]
fn head_on_pairs_pass() {
    for name in ["head_on_0", "head_on_0p1", "head_on_0p3"] {
        assert_safe_and_arrived(name);
    }
}

/// Head-on, with and without a lateral offset: the pair passes within 1.3 times the
/// straight-line time at Vmax (7.5 m at 0.5 m/s: 15 s).
#[test]
fn head_on_pairs_resolve_quickly() {
    for name in ["head_on_0", "head_on_0p1", "head_on_0p3"] {
        let (m, _) = run(&crowd(name));
        for r in &m.robots {
            let t = r.time_to_goal_s.unwrap_or(f64::INFINITY);
            assert!(t <= 1.3 * 15.0, "{name}: {} took {t} s", r.name);
        }
    }
}

fn scene(src: &str) -> Scenario {
    parse_str(src, Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// A robot launched at 0.5 m/s at a wall 0.1 m away cannot stop (it needs 0.25 m).
fn launched_at_a_wall(on_contact: &str) -> Scenario {
    scene(&format!(
        r#"name = "launched"
duration_s = 30.0
[sim]
on_contact = "{on_contact}"
[[robots]]
name = "R1"
start = [0.0, 0.0]
goal = [6.0, 3.0]
velocity = [0.0, 0.5]
[[obstacles]]
name = "W"
shape = {{ polyline = [[-5.0, 0.4], [10.0, 0.4]] }}
"#
    ))
}

#[test]
fn stop_halts_a_robot_at_the_contact_point_for_good() {
    let s = launched_at_a_wall("stop");
    let (m, sim) = run(&s);
    let r = &m.robots[0];
    let c = r.contact.as_ref().expect("a contact");
    assert_eq!(c.with, "W");
    assert!(c.time_s > 0.0 && c.time_s < 1.0, "{c:?}");
    assert!(sim.is_halted(0));
    let clearance = r.min_clearance_m.expect("wall in range");
    assert!(clearance >= -1e-3, "never more than 1 mm inside: {clearance}");
    // It stays where it touched.
    let end = sim.robots[0].state.position;
    assert!((end - bdmp::Vec2::from_array(c.position)).length() < 1e-9, "{end} vs {c:?}");
    assert!((0.4 - end.y - 0.3).abs() < 1e-6, "at the surface: {end}");
    assert!(!r.reached_goal);
    // Halting is an impact, not the robot's control: the acceleration stays within amax.
    assert!(r.max_accel_mps2 <= 0.5 * 1.001, "{}", r.max_accel_mps2);
    // The picture marks where it touched.
    let figure = bdmp::frame::figure_of_run(&s).expect("finite run");
    assert_eq!(figure.robots[0].contact_point, Some(c.point));
    assert!((c.point[1] - 0.4).abs() < 1e-9, "on the wall: {:?}", c.point);
}

#[test]
fn slide_pushes_a_robot_back_to_the_surface_and_lets_it_go_on() {
    let (m, sim) = run(&launched_at_a_wall("slide"));
    let r = &m.robots[0];
    assert!(r.contact.is_some() && !sim.is_halted(0));
    assert!(r.min_clearance_m.expect("wall in range") >= -1e-3);
    assert!(r.path_length_m > 3.0, "went on along the wall: {}", r.path_length_m);
}

#[test]
fn two_robots_launched_at_each_other_stop_touching_not_overlapping() {
    let s = scene(
        r#"name = "launched_pair"
duration_s = 10.0
[[robots]]
name = "R1"
start = [0.0, 0.0]
goal = [5.0, 0.0]
velocity = [0.5, 0.0]
[[robots]]
name = "R2"
start = [0.7, 0.0]
goal = [-5.0, 0.0]
velocity = [-0.5, 0.0]
"#,
    );
    let (m, sim) = run(&s);
    assert_eq!(m.robots[0].contact.as_ref().map(|c| c.with.as_str()), Some("R2"));
    assert_eq!(m.robots[1].contact.as_ref().map(|c| c.with.as_str()), Some("R1"));
    let gap = (sim.robots[0].state.position - sim.robots[1].state.position).length() - 0.6;
    assert!((0.0..1e-3).contains(&gap), "touching: {gap}");
    // Both halted, the run ends without waiting for them.
    assert!(sim.is_halted(0) && sim.is_halted(1) && m.sim_time_s < 10.0, "{}", m.sim_time_s);
}

/// R1 reaches its goal early; R2's path runs through it. R1 yields and comes back: both end at
/// their goals, and R1's arrival is the one that lasted.
#[test]
fn a_robot_pushed_off_its_goal_comes_back() {
    let s = scene(
        r#"name = "goal_in_the_way"
duration_s = 80.0
[[robots]]
name = "R1"
start = [2.0, 1.5]
goal = [2.0, 0.0]
[[robots]]
name = "R2"
start = [-3.0, 0.05]
goal = [7.0, 0.05]
"#,
    );
    let (m, _) = run(&s);
    for r in &m.robots {
        assert!(r.reached_goal, "{} ends {:.3} m away", r.name, r.final_distance_to_goal_m);
        assert!(r.final_distance_to_goal_m <= s.goal_tolerance_m);
        assert!(r.contact.is_none());
    }
    // R1 first arrived at 4.6 s, made way for R2 (up to 0.88 m off its goal) and came back: the
    // arrival that counts is the last one (17.2 s).
    let r1 = &m.robots[0];
    assert!(r1.time_to_goal_s.expect("at its goal") > 10.0, "R1 arrived for good at {:?}", r1.time_to_goal_s);
}

/// A robot at rest in a pocket of static clutter (a disc close ahead, towards the goal, boxes
/// left, right and behind, all 0.1 m from it): it never moves towards an obstacle it is within
/// 0.1 m of, and never starts and stops in turn for more than 3 periods running. (Before the
/// start rule at rest it crept backwards in stop-go periods into the box behind it.)
#[test]
fn a_robot_at_rest_in_a_pocket_neither_creeps_nor_stops_and_goes() {
    let s = scene(
        r#"name = "pocket"
duration_s = 40.0
[[robots]]
name = "R1"
start = [0.0, 0.0]
goal = [5.0, 0.0]
[[obstacles]]
name = "ahead"
shape = { circle = { radius_m = 0.35 } }
position = [0.75, 0.0]
[[obstacles]]
name = "left"
shape = { polygon = [[-0.5, 0.4], [0.45, 0.4], [0.45, 0.9], [-0.5, 0.9]] }
[[obstacles]]
name = "right"
shape = { polygon = [[-0.5, -0.9], [0.45, -0.9], [0.45, -0.4], [-0.5, -0.4]] }
[[obstacles]]
name = "behind"
shape = { polygon = [[-0.9, -0.35], [-0.4, -0.35], [-0.4, 0.35], [-0.9, 0.35]] }
"#,
    );
    let mut sim = Simulation::new(&s);
    let mut last_moving: Option<bool> = None;
    let mut flips_running = 0;
    while !sim.is_done() {
        let before = sim.robots[0].state.position;
        let t = sim.time_s();
        // Obstacles within 0.1 m at the period's start: the robot must not get closer to them.
        let near: Vec<(usize, f64)> = sim
            .obstacles
            .iter()
            .enumerate()
            .map(|(k, o)| (k, o.shape.signed_distance(o.motion.state_at(t).0, before) - 0.3))
            .filter(|&(_, c)| c < 0.1 + 1e-9)
            .collect();
        sim.step_period().expect("the scene runs with finite states");
        let after = sim.robots[0].state.position;
        for (k, c) in near {
            let o = &sim.obstacles[k];
            let now = o.shape.signed_distance(o.motion.state_at(sim.time_s()).0, after) - 0.3;
            assert!(now >= c - 1e-9, "at {t:.1} s it moved towards {} ({c:.4} -> {now:.4} m)", o.name);
        }
        let moving = sim.robots[0].state.velocity.length() > 1e-9;
        if last_moving.is_some_and(|m| m != moving) {
            flips_running += 1;
        } else {
            flips_running = 0;
        }
        assert!(flips_running <= 3, "speed alternates between 0 and non-zero at {t:.1} s");
        last_moving = Some(moving);
    }
    let m = sim.metrics();
    assert!(m.robots[0].contact.is_none());
    assert!(m.robots[0].min_clearance_m.expect("in range") >= 0.1 - 1e-9, "{:?}", m.robots[0].min_clearance_m);
}
