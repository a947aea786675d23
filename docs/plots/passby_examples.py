#!/usr/bin/env python3
"""Writes the pass-by example jobs of issue 4 into examples/passby/ from the
thesis-table grounds and tracks in examples/grounds and examples/tracks.

Sites (thesis ch. 7-8): the Mk3 coach on the lighter, heavier and slab tracks
on the softer ground at 25, 60, 83 m/s (section 7.7.2, receivers 5, 10, 20 m);
Ledsgard with the X2000 test train at 70 and 200 km/h (receivers 7.5, 15 m),
on the thesis's centre-line contact and on the strip mean;
Via Tedalda, five ETR500 cars at 25 m/s (13, 26.2 m); Burton Joyce, five HAA
wagons at 14 m/s (10 m). Where the thesis's vehicle data were confidential or
not given (X2000, ETR500), a stand-in is used and the job's notes say which.
Roughness: the thesis uses a measured 'good' main-line profile (fig 8.19)
that it does not tabulate; the stand-in is FRA class 6 (docs/roughness.md).
"""
import json, os

ROOT = os.path.join(os.path.dirname(__file__), '..', '..')
def load(p): return json.load(open(os.path.join(ROOT, p)))
def dump(name, job):
    with open(os.path.join(ROOT, 'examples', 'passby', name), 'w') as f:
        json.dump(job, f, indent=1)
        f.write('\n')

ROUGH = {"preset": "fra_class_6",
         "notes": "stand-in for the thesis's measured 'good' main-line rail profile (fig 8.19, not tabulated)"}
softer = load('examples/grounds/softer_table_1_7.json')
for tname, tfile in [('lighter', 'lighter_table_1_8'), ('heavier', 'heavier_table_1_9'), ('slab', 'slab_table_7_2')]:
    track = load('examples/tracks/%s.json' % tfile)
    for c in (25, 60, 83):
        dump('mk3_%s_softer_%d.json' % (tname, c), {
            "kind": "passby",
            "notes": "thesis section 7.7.2, figs 7.17-7.29: one Mk3 coach (table 1.1) on the %s track on the softer ground (table 1.7) at %d m/s" % (tname, c),
            "site": {"ground": softer, "track": track},
            "train": {"vehicles": [{"preset": "mk3_coach"}]},
            "speed": c, "receivers": [{"y": 5}, {"y": 10}, {"y": 20}],
            "roughness": ROUGH, "frequency_range": [1, 100]})

# Ledsgard: X2000 stand-in. Geometry from table 8.3 (bogie centres, wheelbases,
# vehicle centre spacing); suspension of the Mk3 coach; body masses for each
# vehicle's mean axle load in table 8.3 (type I vehicles load their axles equally).

led_g = load('examples/grounds/ledsgard_table_8_1.json')
led_t = load('examples/tracks/ledsgard_table_8_2.json')
train = load('examples/ledsgard_x2000_200kmh_field.json')['axles']
veh = []
groups = [train[0:4], train[4:8], train[8:12], train[12:16], train[16:20]]
lengths = [21.75, 24.95, 24.95, 24.95, 16.75]
g, MB, MW = 9.81, 2707.0, 1375.0
for grp, L in zip(groups, lengths):
    x = [a['position'] for a in grp]
    P = sum(a['load'] for a in grp) / 4
    lw = (x[0] - x[1]) / 2
    lb = ((x[0] + x[1]) / 2 - (x[2] + x[3]) / 2) / 2
    veh.append({"preset": "mk3_coach", "length": L, "bogie_centre_half_distance": round(lb, 4),
                "bogie_wheelbase_half": round(lw, 4), "body_mass": round(4 * (P / g - MB / 2 - MW), 1)})
for kmh in (70, 200):
    dump('ledsgard_x2000_%dkmh.json' % kmh, {
        "kind": "passby",
        "notes": "thesis figs 8.20-8.23: Ledsgard (tables 8.1-8.2), X2000 test train at %d km/h, on the default strip-mean contact (the thesis's centre line: the _centre_line file). The X2000's vehicle data were given to the thesis in confidence: stand-in = five type I vehicles with the Mk3 coach's suspension, the axle geometry of table 8.3 and body masses giving each vehicle's mean axle load of table 8.3 (the axles of one vehicle are then loaded equally; table 8.3 differs by up to 17 %% on the first vehicle)" % kmh,
        "site": {"ground": led_g, "track": led_t},
        "train": {"vehicles": veh}, "speed": round(kmh / 3.6, 4),
        "receivers": [{"y": 7.5}, {"y": 15}], "roughness": ROUGH, "frequency_range": [1, 100]})
    # the same on the thesis's centre-line contact (docs/model.md, "The
    # contact"): it is active at 70-80 Hz here, the strip mean is not
    dump('ledsgard_x2000_%dkmh_centre_line.json' % kmh, {
        "kind": "passby",
        "notes": "as ledsgard_x2000_%dkmh.json, on the thesis's centre-line contact (track.contact, thesis eq 5.35): it is not passive at Ledsgard at 70-80 Hz, and the job warns" % kmh,
        "site": {"ground": led_g, "track": dict(led_t, contact="centre_line")},
        "train": {"vehicles": veh}, "speed": round(kmh / 3.6, 4),
        "receivers": [{"y": 7.5}, {"y": 15}], "roughness": ROUGH, "frequency_range": [1, 100]})
    # and on the rigid strip (stress solved for), at 200 km/h: the three
    # contacts side by side (docs/validation.md §7, docs/plots/contacts.gp)
    if kmh == 200:
        dump('ledsgard_x2000_200kmh_rigid.json', {
            "kind": "passby",
            "notes": "as ledsgard_x2000_200kmh.json, on the rigid-strip contact (track.contact \"rigid\": the strip moves as a rigid body across its width, the contact stress solved for)",
            "site": {"ground": led_g, "track": dict(led_t, contact="rigid")},
            "train": {"vehicles": veh}, "speed": round(200 / 3.6, 4),
            "receivers": [{"y": 7.5}, {"y": 15}], "roughness": ROUGH, "frequency_range": [1, 100]})
    dump('ledsgard_x2000_%dkmh_axles.json' % kmh, {
        "kind": "passby",
        "notes": "Ledsgard, X2000 at %d km/h: the quasi-static part alone from the exact axle loads of table 8.3" % kmh,
        "site": {"ground": led_g, "track": led_t},
        "train": {"axles": train}, "speed": round(kmh / 3.6, 4),
        "receivers": [{"y": 7.5}, {"y": 15}], "frequency_range": [1, 100]})

dump('via_tedalda_etr500_25.json', {
    "kind": "passby",
    "notes": "thesis figs 8.26-8.27: Via Tedalda (tables 8.4-8.5, embankment E = 2e7 as the thesis found closest), five ETR500 cars at 25 m/s. No ETR500 data in the thesis: stand-in = five Mk3 coaches (table 1.1).",
    "site": {"ground": load('examples/grounds/via_tedalda_table_8_4.json'),
             "track": load('examples/tracks/via_tedalda_table_8_5.json')},
    "train": {"vehicles": [{"preset": "mk3_coach", "count": 5}]}, "speed": 25,
    "receivers": [{"y": 13}, {"y": 26.2}], "roughness": ROUGH, "frequency_range": [1, 100]})
dump('burton_joyce_haa_14.json', {
    "kind": "passby",
    "notes": "thesis fig 8.36: Burton Joyce (tables 8.6-8.7), five loaded HAA wagons (table 1.1) at 14 m/s",
    "site": {"ground": load('examples/grounds/burton_joyce_table_8_6.json'),
             "track": load('examples/tracks/burton_joyce_table_8_7.json')},
    "train": {"vehicles": [{"preset": "haa_wagon", "count": 5}]}, "speed": 14,
    "receivers": [{"y": 10}], "roughness": ROUGH, "frequency_range": [1, 100]})
