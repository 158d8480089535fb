//! The OMEGA (Mars Express) cooler against the paper's text and figures (issue #2, model reference §13.2).

mod common;
use common::{cycle, preset, rel};

/// Input power and net cooling within 3 % of 1.35 W and 80.5 mW; exergy shares within 1.5
/// points of Fig. 5 (issue #2's tolerances: the targets are read off the paper's figures).
#[test]
fn calibrated_preset_meets_the_papers_budget() {
    let (p, i) = preset("omega");
    let (a, _) = cycle(&p, &i);
    assert!(rel(a.input_power, 1.35) < 0.03, "input {}", a.input_power);
    assert!(
        rel(a.net_cooling_power, 0.0805) < 0.03,
        "cooling {}",
        a.net_cooling_power
    );
    let x = a.exergy_loss;
    let share = |v: f64| 100.0 * v / a.input_power;
    let conduction = share(x.conduction);
    let friction = share(x.mechanical_friction);
    let others = share(x.work() + x.heat() - x.conduction - x.mechanical_friction);
    println!("exergy shares: conduction {conduction:.2} %, friction {friction:.2} %, others {others:.2} %, cooling {:.2} %", share(a.net_cooling_power * (i.T_hot / i.T_cold - 1.0)));
    assert!((conduction - 35.7).abs() < 1.5);
    assert!((friction - 17.0).abs() < 1.5);
    assert!((others - 30.8).abs() < 1.5);
}

/// Model reference §13.2 rankings: friction the largest work loss, hysteresis next ("also considerable"),
/// the passage flow the smallest; conduction the largest heat loss, then the shuttle. Calibrated
/// preset only: with the uncalibrated "max" regenerator flow loss (364 mW) that loss, not
/// friction (126 mW), is the largest, against the paper's text.
#[test]
fn loss_rankings() {
    {
        let machine = "omega";
        let (p, i) = preset(machine);
        let l = cycle(&p, &i).0.loss;
        let mut work = [
            ("regenerator_flow", l.regenerator_flow),
            ("passage_flow", l.passage_flow),
            ("finite_speed", l.finite_speed),
            ("hysteresis", l.hysteresis),
            ("mechanical_friction", l.mechanical_friction),
        ];
        work.sort_by(|a, b| b.1.total_cmp(&a.1));
        assert_eq!(work[0].0, "mechanical_friction", "{machine} {work:?}");
        assert_eq!(work[4].0, "passage_flow", "{machine} {work:?}");
        assert_eq!(work[1].0, "hysteresis", "{machine} {work:?}");
        let mut heat = [
            ("regenerator_thermal", l.regenerator_thermal),
            ("shuttle", l.shuttle),
            ("pump", l.pump),
            ("conduction", l.conduction),
        ];
        heat.sort_by(|a, b| b.1.total_cmp(&a.1));
        assert_eq!(heat[0].0, "conduction", "{machine} {heat:?}");
        assert_eq!(heat[1].0, "shuttle", "{machine} {heat:?}");
    }
}

/// The intermediate numbers model reference §4 and §8 quote for the uncalibrated defaults (~1 %).
#[test]
fn spec_intermediate_values() {
    let (p, i) = preset("omega-uncalibrated");
    let (a, _) = cycle(&p, &i);
    assert!(rel(a.input_power, 1.50) < 0.01, "{}", a.input_power);
    assert!(
        rel(a.net_cooling_power, 0.086) < 0.01,
        "{}",
        a.net_cooling_power
    );
    assert!(rel(a.loss.hysteresis, 0.121) < 0.01);
    assert!(rel(a.loss.shuttle, 0.0292) < 0.01);
    assert!(rel(a.loss.pump, 0.0107) < 0.01);
    assert!(rel(a.loss.conduction, 0.174) < 0.01);
    assert!(rel(a.loss.mechanical_friction, 0.126) < 0.01);
}
