"""The paper's numbers (Li & Grosu 2017) that the scripts set ours beside."""

# Table 3 (PPG-102) [W]: (term, our output name or None, Li & Grosu, Walker et al., Atrey et al.,
# experiment); None where a column has no entry.
TABLE3 = [
    ("indicated power", "cycle.indicated_power", 4071.32, 4920.52, 5541.04, None),
    ("freezer flow loss", "cycle.loss.freezer_flow", 394.66, 371.02, 287.73, None),
    ("cooler flow loss", "cycle.loss.cooler_flow", 88.07, 117.31, 81.04, None),
    ("regenerator flow loss", "cycle.loss.regenerator_flow", 2212.82, 312.88, 434.03, None),
    ("mechanical friction", "cycle.loss.mechanical_friction", 2958.69, 2456.49, 2718.78, None),
    ("finite speed loss", "cycle.loss.finite_speed", 127.48, None, None, None),
    ("hysteresis loss", "cycle.loss.hysteresis", 9.25, None, None, None),
    ("total mechanical power", "cycle.input_power", 9862.29, 8188.29, 9062.63, 9000.0),
    ("indicated cooling power", "cycle.indicated_cooling_power", 1450.90, 1379.23, 1567.67, None),
    ("regenerator imperfection loss", "cycle.loss.regenerator_thermal", 380.68, 282.38, 277.2, None),
    ("shuttle heat loss", "cycle.loss.shuttle", 18.38, 57.07, 66.44, None),
    ("pumping loss", "cycle.loss.pump", 31.70, 103.03, 113.29, None),
    ("conduction", "cycle.loss.conduction", 3.2, 3.20, 3.20, None),
    ("P-V loss due to pressure drop", None, None, None, 89.94, None),
    ("net cooling power", "cycle.net_cooling_power", 1016.94, 933.51, 1017.74, 1000.0),
]

# OMEGA (model reference §13.2): net cooling [W], input power [W], exergy shares of the input [%] (Fig. 5).
OMEGA = {
    "net_cooling_power": 0.0805,
    "input_power": 1.35,
    "exergy_share_conduction": 35.7,
    "exergy_share_mechanical_friction": 17.0,
    "exergy_share_others": 30.8,
    "exergy_share_cooling": 16.5,
}
