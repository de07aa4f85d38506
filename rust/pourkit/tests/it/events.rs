//! Events a lesson can grade: the transfer matrix balances with the ledger at every step of the
//! lab scene, in both models, across a save and a load; each step's events add up to what its
//! stats say landed; and a scripted lesson ("pour 50 mL into the beaker without spilling") is
//! graded from the events alone, passing a careful pour and failing a spill and an overpour.

use std::collections::BTreeMap;
use std::sync::Arc;

use pourkit::glam::{Quat, Vec3};
use pourkit::{
    Cavity, ContainerId, Event, EventKind, FallingModel, Sink, Source, TapParams, World,
    WorldParams,
};

/// The transfers balance with the ledger, to `1e-12` of what entered the world: what each
/// source let go is what it delivered plus what of it is still falling; the spilled, initial,
/// emitted and falling totals are the ledger's; each container holds what came in less what it
/// let go.
pub fn balanced(world: &World) {
    let l = world.ledger();
    let tolerance = 1e-12 * (l.initial + l.emitted).max(1e-12);
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= tolerance,
            "t = {}: {what}: {a:e} against {b:e} (off by {:e})",
            world.time(),
            (a - b).abs()
        );
    };
    let released: BTreeMap<Source, f64> = world.released().collect();
    let falling: BTreeMap<Source, f64> = world.falling_by_source().into_iter().collect();
    let mut delivered: BTreeMap<Source, f64> = BTreeMap::new();
    let mut into: BTreeMap<ContainerId, f64> = BTreeMap::new();
    let mut spilled = 0.0;
    for (from, to, volume) in world.transfers() {
        assert!(volume > 0.0, "{from:?} -> {to:?}: {volume:e}");
        *delivered.entry(from).or_default() += volume;
        match to {
            Sink::Spilled => spilled += volume,
            Sink::Container(c) => *into.entry(c).or_default() += volume,
        }
    }
    for from in delivered.keys().chain(falling.keys()) {
        assert!(
            released.contains_key(from),
            "{from:?} delivered but let nothing go"
        );
    }
    for (from, &left) in &released {
        let out = delivered.get(from).copied().unwrap_or(0.0);
        let flying = falling.get(from).copied().unwrap_or(0.0);
        close(left, out + flying, &format!("{from:?} let go"));
    }
    close(spilled, l.spilled, "spilled");
    close(falling.values().sum(), l.falling, "falling");
    close(
        released.get(&Source::Initial).copied().unwrap_or(0.0),
        l.initial,
        "initial",
    );
    let taps = released.iter().filter(|(s, _)| matches!(s, Source::Tap(_)));
    close(taps.map(|(_, v)| v).sum(), l.emitted, "emitted");
    for (id, c) in world.containers() {
        let came = into.get(&id).copied().unwrap_or(0.0);
        let left = released.get(&Source::Container(id)).copied().unwrap_or(0.0);
        close(c.volume(), came - left, &format!("{id} holds"));
    }
}

/// Each step's own events: the pours add up to what the stats say was caught, the spills to
/// what was spilled; times are the step's end; the log's count moves on by the stats' count.
fn step_checked(world: &mut World, dt: f64) -> Vec<Event> {
    let seen = world.event_count();
    let stats = world.step(dt).expect("step");
    assert_eq!(world.event_count() - seen, stats.events as u64);
    let events: Vec<Event> = world.events_since(seen).copied().collect();
    assert_eq!(events.len(), stats.events);
    let (mut caught, mut spilled) = (0.0, 0.0);
    for e in &events {
        assert_eq!(e.time, world.time());
        match e.kind {
            EventKind::Poured { volume, .. } => caught += volume,
            EventKind::Spilled { volume, .. } => spilled += volume,
            _ => {}
        }
    }
    let scale = 1e-12 * (stats.caught + stats.spilled).max(1e-18);
    assert!(
        (caught - stats.caught).abs() <= scale,
        "{caught:e} {stats:?}"
    );
    assert!(
        (spilled - stats.spilled).abs() <= scale,
        "{spilled:e} {stats:?}"
    );
    events
}

/// The lab scene with every feature on, 10 s of frames that vary: the matrix balances at every
/// step and after a save and a load; the run makes the events the scene scripts (the tap runs,
/// liquid first reaches the cup, the cup pours into the beaker and spills some).
fn lab_balances(model: FallingModel) {
    let mut world = super::save::lab(model);
    balanced(&world);
    let mut all = Vec::new();
    for (i, dt) in crate::random_frames(5, 600, 1.0 / 144.0, 1.0 / 30.0)
        .into_iter()
        .enumerate()
    {
        all.extend(step_checked(&mut world, dt));
        balanced(&world);
        if i == 300 {
            let loaded = World::load(&world.save()).expect("load");
            assert!(loaded == world);
            balanced(&loaded);
            world = loaded;
        }
    }
    let ids: Vec<ContainerId> = world.containers().map(|(id, _)| id).collect();
    let (cup, beaker) = (ids[0], ids[1]);
    let first = all.iter().find_map(|e| match e.kind {
        EventKind::FirstLiquid { container } => Some(container),
        _ => None,
    });
    assert_eq!(first, Some(cup), "the tap fills the cup first");
    let poured: f64 = all
        .iter()
        .filter_map(|e| match e.kind {
            EventKind::Poured {
                from: Source::Container(c),
                into,
                volume,
            } if c == cup && into == beaker => Some(volume),
            _ => None,
        })
        .sum();
    let matrix = world
        .transfers()
        .find(|&(from, to, _)| from == Source::Container(cup) && to == Sink::Container(beaker))
        .map(|(_, _, v)| v);
    let matrix = matrix.expect("the cup poured into the beaker");
    assert!(poured > 1e-6, "{poured:e}");
    assert!(
        (poured - matrix).abs() <= 1e-12 * matrix,
        "{poured:e} {matrix:e}"
    );
    assert!(all.windows(2).all(|w| w[0].time <= w[1].time));
}

#[test]
fn the_lab_scenes_transfers_balance_with_the_ledger_key_particles() {
    lab_balances(FallingModel::KeyParticles);
}

#[test]
fn the_lab_scenes_transfers_balance_with_the_ledger_dense_particles() {
    lab_balances(FallingModel::DenseParticles);
}

/// What a lesson's grader sees: the liquid from `cup` that reached `beaker` and what of it was
/// spilled, m³, summed from the events alone.
fn graded(events: &[Event], cup: ContainerId, beaker: ContainerId) -> (f64, f64) {
    let from_cup = Source::Container(cup);
    let (mut poured, mut spilled) = (0.0, 0.0);
    for e in events {
        match e.kind {
            EventKind::Poured { from, into, volume } if from == from_cup && into == beaker => {
                poured += volume;
            }
            EventKind::Spilled { from, volume } if from == from_cup => spilled += volume,
            _ => {}
        }
    }
    (poured, spilled)
}

/// "Pour 50 mL into the beaker without spilling": within 5 mL of 50 mL, nothing spilled.
fn passes(events: &[Event], cup: ContainerId, beaker: ContainerId) -> bool {
    let (poured, spilled) = graded(events, cup, beaker);
    (poured - 50e-6).abs() <= 5e-6 && spilled == 0.0
}

/// A student's pour: a cup of 150 mL held `offset` m beside a beaker's axis (x), tipped toward
/// it at 40°/s until it has lost `stop_at` m³, then set upright at 200°/s; 4 s at 60 Hz. Returns
/// the run's events and the two ids.
fn lesson(offset: f32, stop_at: f64) -> (Vec<Event>, ContainerId, ContainerId) {
    let mut world = World::new(WorldParams::default()).expect("params");
    let beaker = Arc::new(Cavity::beaker(0.045, 0.1, 0.008, 48).expect("beaker"));
    let beaker = crate::add(&mut world, beaker, Vec3::ZERO, 0.0);
    let at = Vec3::new(offset, 0.15, 0.0);
    let cup = Arc::new(Cavity::cup(0.035, 0.09, 48).expect("cup"));
    let cup = crate::add(&mut world, cup, at, 150e-6);
    let seen = world.event_count();
    let (mut tilt, mut stopping) = (0.0_f32, false);
    let dt = 1.0 / 60.0;
    for _ in 0..240 {
        let lost = 150e-6 - world.container(cup).expect("cup").volume();
        stopping |= lost >= stop_at;
        tilt = if stopping {
            (tilt - 200.0 * dt as f32).max(0.0)
        } else {
            (tilt + 40.0 * dt as f32).min(120.0)
        };
        let turn = Quat::from_rotation_z(-tilt.to_radians());
        world.set_container_pose(cup, at, turn).expect("pose");
        world.step(dt).expect("step");
        balanced(&world);
    }
    let events = world.events_since(seen).copied().collect();
    (events, cup, beaker)
}

#[test]
fn a_lesson_is_graded_from_its_events_alone() {
    // A careful pour over the beaker: about 50 mL in, nothing spilled.
    let (events, cup, beaker) = lesson(-0.11, 42e-6);
    let (poured, spilled) = graded(&events, cup, beaker);
    assert!(
        passes(&events, cup, beaker),
        "{poured:e} in, {spilled:e} spilled"
    );
    // The same pour held too far from the beaker: part of the stream misses it.
    let (events, cup, beaker) = lesson(-0.17, 42e-6);
    let (poured, spilled) = graded(&events, cup, beaker);
    assert!(
        spilled > 1e-6 && poured > 1e-6,
        "{poured:e} in, {spilled:e} spilled"
    );
    assert!(!passes(&events, cup, beaker));
    // Over the beaker but not stopped in time: too much.
    let (events, cup, beaker) = lesson(-0.11, 80e-6);
    let (poured, spilled) = graded(&events, cup, beaker);
    assert!(poured > 60e-6, "{poured:e} in, {spilled:e} spilled");
    assert!(!passes(&events, cup, beaker));
}

#[test]
fn marks_taps_and_emptying_are_events() {
    let mut world = World::new(WorldParams::default()).expect("params");
    let tap = world
        .add_tap(TapParams {
            position: Vec3::new(0.0, 0.3, 0.0),
            flow_rate: 20e-6,
            open: false,
            ..TapParams::default()
        })
        .expect("tap");
    let cup = Arc::new(Cavity::cup(0.03, 0.1, 32).expect("cup"));
    let cup = crate::add(&mut world, cup, Vec3::ZERO, 0.0);
    assert_eq!(world.add_mark(cup, 10e-6).expect("mark"), 0);
    assert_eq!(world.add_mark(cup, 30e-6).expect("mark"), 1);
    assert!(world.add_mark(cup, 1.0).is_err(), "more than the cup holds");
    assert_eq!(world.marks(cup).expect("marks"), [10e-6, 30e-6]);
    world.set_tap_open(tap, true).expect("open");
    world.set_tap_open(tap, true).expect("open again: no event");
    for _ in 0..60 {
        world.step(1.0 / 60.0).expect("step");
    }
    world.set_tap_open(tap, false).expect("close");
    for _ in 0..60 {
        world.step(1.0 / 60.0).expect("step");
    }
    // Turned over: it empties, the level falling past both marks.
    let at = Vec3::ZERO;
    for i in 1..=120 {
        let turn = Quat::from_rotation_z(-(i as f32 * 1.5).min(150.0).to_radians());
        world.set_container_pose(cup, at, turn).expect("pose");
        world.step(1.0 / 60.0).expect("step");
    }
    let held = world.container(cup).expect("cup").volume();
    let kinds: Vec<EventKind> = world
        .events_since(0)
        .map(|e| e.kind)
        .filter(|k| !matches!(k, EventKind::Poured { .. } | EventKind::Spilled { .. }))
        .collect();
    let crossed = |mark, rising| EventKind::MarkCrossed {
        container: cup,
        mark,
        volume: [10e-6, 30e-6][mark],
        rising,
    };
    let mut want = vec![
        EventKind::TapOpened { tap },
        EventKind::FirstLiquid { container: cup },
        crossed(0, true),
        EventKind::TapClosed { tap },
        crossed(0, false),
        EventKind::Emptied { container: cup },
    ];
    // 20 mL/s for a second (what is still falling as it closes lands after): past the first
    // mark, not the second.
    let filled: f64 = world
        .transfers()
        .filter(|&(f, t, _)| f == Source::Tap(tap) && t == Sink::Container(cup))
        .map(|(_, _, v)| v)
        .sum();
    assert!(filled > 10e-6 && filled < 30e-6, "{filled:e}");
    assert!(held < pourkit::EMPTY_VOLUME, "{held:e}");
    if kinds.iter().position(|k| *k == crossed(0, true))
        > kinds
            .iter()
            .position(|k| *k == EventKind::TapClosed { tap })
    {
        want.swap(2, 3);
    }
    assert_eq!(kinds, want);
}

#[test]
fn a_container_filled_past_its_rim_overflows() {
    let mut world = World::new(WorldParams::default()).expect("params");
    world
        .add_tap(TapParams {
            position: Vec3::new(0.0, 0.3, 0.0),
            flow_rate: 40e-6,
            ..TapParams::default()
        })
        .expect("tap");
    let cup = Arc::new(Cavity::cup(0.02, 0.05, 32).expect("cup"));
    let holds = cup.volume();
    let cup = crate::add(&mut world, cup, Vec3::ZERO, holds - 5e-6);
    let mut over = 0.0;
    for _ in 0..120 {
        world.step(1.0 / 60.0).expect("step");
        balanced(&world);
    }
    for e in world.events_since(0) {
        if let EventKind::Overflowed { container, volume } = e.kind {
            assert_eq!(container, cup);
            over += volume;
        }
    }
    // Everything it let go went over the rim while the tap filled it.
    let left = world
        .released()
        .find(|&(s, _)| s == Source::Container(cup))
        .map(|(_, v)| v);
    let left = left.expect("it overflowed");
    assert!(left > 30e-6, "{left:e}");
    assert!((over - left).abs() <= 1e-12 * left, "{over:e} {left:e}");
}
