"""A small but complete, valid project document for the projects tests: every table, most optional fields."""


def complete_document() -> dict:
    """A two-span girder on a pier, three vehicles (library car, moving forces, custom FE cart), two analyses."""
    joints = [{"id": f"J{k}", "x": 5.0 * k, "y": 0.0, "z": 0.0, "restraint": r}
              for k, r in enumerate(["xyzX", "", "", "", "yzX"])]
    joints += [{"id": "P", "x": 10.0, "y": 0.0, "z": -5.0, "restraint": "xyzXYZ"},
               {"id": "D", "x": 10.0, "y": 0.0, "z": 1.0}]
    members = [{"id": f"M{k + 1}", "i": f"J{k}", "j": f"J{k + 1}", "material": "C50", "section": "box"}
               for k in range(4)]
    members[0].update(type="beam", orientation=[0.0, 0.0, 1.0], mass="consistent")
    members.append({"id": "pier", "type": "truss", "i": "P", "j": "J2", "material": "C50", "section": "box",
                    "mass": "lumped"})
    cart = {
        "materials": [{"id": "steel", "E": 2.1e11, "density": 7850.0}],
        "sections": [{"id": "bar", "A": 0.01, "Iy": 1e-4, "Iz": 1e-4, "J": 2e-4}],
        "joints": [{"id": "front", "x": 0.0, "y": 0.0, "z": 1.0, "restraint": "xyXYZ"},
                   {"id": "rear", "x": -4.0, "y": 0.0, "z": 1.0, "restraint": "xyXYZ"},
                   {"id": "w1", "x": 0.0, "y": 0.0, "z": 0.0, "restraint": "xyXYZ"},
                   {"id": "w2", "x": -4.0, "y": 0.0, "z": 0.0, "restraint": "xyXYZ"}],
        "members": [{"id": "body", "i": "front", "j": "rear", "material": "steel", "section": "bar"}],
        "rigid_links": [],
        "springs": [{"id": f"s{k}", "i": f"w{k}", "j": j, "k": [0.0, 0.0, 1e6, 0.0, 0.0, 0.0]}
                    for k, j in ((1, "front"), (2, "rear"))],
        "dashpots": [{"id": "d1", "i": "w1", "j": "front", "c": [0.0, 0.0, 1e4, 0.0, 0.0, 0.0]}],
        "masses": [{"id": "load", "joint": "front", "m": 2000.0},
                   {"id": "wheel1", "joint": "w1", "m": 500.0}, {"id": "wheel2", "joint": "w2", "m": 500.0}],
    }
    return {
        "format": "vtsi-project",
        "schema_version": 3,
        "name": "Two-span test girder",
        "description": "Hand-made for the tests: every table once.",
        "self_weight": True,
        "damping": {"f1": 2.0, "f2": 30.0, "zeta": 0.01},
        "materials": [{"id": "C50", "E": 3.6e10, "G": 1.5e10, "density": 2500.0}],
        "sections": [{"id": "box", "A": 7.0, "Iy": 7.5, "Iz": 40.0, "J": 15.0, "Ip": 47.5}],
        "joints": joints,
        "members": members,
        "rigid_links": [{"id": "R1", "master": "J2", "slave": "D"}],
        "springs": [{"id": "S1", "i": "P", "j": None, "k": [1e9] * 6}],
        "dashpots": [{"id": "C1", "i": "P", "j": "J2", "c": [0.0, 0.0, 1e5, 0.0, 0.0, 0.0]}],
        "masses": [{"id": "m1", "joint": "D", "m": 1000.0, "Ixx": 0.0, "Iyy": 10.0, "Izz": 0.0}],
        "joint_loads": [{"id": "F1", "joint": "J1", "F": [0.0, 0.0, -1e4, 0.0, 0.0, 0.0]}],
        "member_loads": [{"id": "ballast", "member": "M1", "w": 1.2e5, "direction": "gravity", "mass": True},
                         {"id": "wind", "member": "M2", "w": 1e3, "direction": [0.0, 1.0, 0.0]}],
        "tracks": [{"id": "T", "members": ["M1", "M2", "M3", "M4"], "approach": 10.0, "exit": 10.0}],
        "irregularities": [
            {"id": "bump", "kind": "points", "points": [[0.0, 0.0], [1.0, 0.001], [2.0, 0.0]],
             "interpolation": "cubic"},
            {"id": "step", "kind": "points", "points": [[0.0, 0.0], [1.0, 0.002]], "interpolation": "linear"},
            {"id": "german", "kind": "psd", "family": "German", "level": "low", "length": 60.0,
             "band": [1.0, 80.0], "seed": 1, "taper": 5.0},
            {"id": "fra", "kind": "psd", "family": "FRA", "level": 5, "length": 40.0},
        ],
        "vehicles": [
            {"id": "ice3", "template": "ice3_coach", "parameters": {"m_w": 1800.0, "overhang": None},
             "hertz_stiffness": 1.2e9},
            {"id": "axles", "template": "moving_forces",
             "parameters": {"axle_loads": [1.7e5, 1.7e5], "axle_x": [0.0, 2.5], "length": 4.0}},
            {"id": "wagon", "template": "two_axle_car",
             "parameters": {"m_c": 2e4, "J_c": 1e5, "k": 1e6, "axle_spacing": 8.0}},
            {"id": "cart", "template": "custom", "structure": cart, "wheels": ["w1", "w2"]},
        ],
        "trains": [{"id": "pair", "cars": [{"vehicle": "ice3"}, {"vehicle": "ice3", "gap": 0.5}]},
                   {"id": "mixed", "cars": [{"vehicle": "axles"}, {"vehicle": "wagon"}, {"vehicle": "cart"}]}],
        "analyses": [
            {"id": "run", "train": "pair", "track": "T", "speed": 69.4, "dt": 0.002, "duration": None,
             "tail": 0.5, "start": None, "irregularity": "german", "interpolation": "bspline",
             "knots_per_element": 2, "track_profile": "level", "bridge": {"representation": "full"},
             "output_joints": ["J2"], "output_members": ["M2"], "f_interest": 30.0},
            {"id": "standing", "train": "mixed", "track": "T", "speed": 0, "dt": 0.01, "duration": 1.0,
             "start": 5.0, "irregularity": None, "interpolation": "hermite", "track_profile": "follows",
             "bridge": {"representation": "modal", "n_modes": 4, "f_max": None}},
        ],
    }
