"""One look per optimizer for the comparison plots: a hue per optimizer family, the same in every
comparison, and within a family a shade, a line style and a marker per optimizer, the same in
every plot of a comparison (the look depends only on the set of optimizers compared, not on the
order of the config or of a CSV).

Families: "paper" (local-search), "baseline" (random-search), "structure" (ramp-search,
path-guided, beam, map-elites), "nlopt" (nlopt:*), "pagmo" (pagmo:*). An optimizer run over an
encoding belongs to the family of the optimizer that searches it (chains-cmaes is pagmo)."""
from collections import namedtuple

FAMILIES = ("paper", "baseline", "structure", "nlopt", "pagmo")
FAMILY_TITLES = {"paper": "the paper's local search", "baseline": "baseline", "structure": "structure-finding",
                 "nlopt": "NLopt", "pagmo": "pagmo2"}
# Shades of one hue per family, darkest first, each dark enough for a thin line on white.
PALETTES = {
    "paper": ["#08306b", "#2171b5", "#6baed6"],
    "baseline": ["#525252", "#969696"],
    "structure": ["#d62728", "#ff7f0e", "#8c564b", "#e6a000"],
    "nlopt": ["#00441b", "#238b45", "#74c476", "#006d2c", "#41ab5d", "#a1d99b"],
    "pagmo": ["#3f007d", "#6a51a3", "#9e9ac8", "#54278f", "#807dba", "#c2a5cf"],
}
LINESTYLES = ["-", "--", "-.", ":"]
MARKERS = ["o", "s", "^", "D", "v", "P", "X", "*", "<", ">"]
# The registry's order (droptort optimizers), which orders the members of a family.
KNOWN = ["local-search", "random-search", "ramp-search", "map-elites", "path-guided", "beam"] + [
    "nlopt:" + a for a in (
        "LN_COBYLA LN_BOBYQA LN_NEWUOA LN_NEWUOA_BOUND LN_PRAXIS LN_NELDERMEAD LN_SBPLX LN_AUGLAG AUGLAG "
        "GN_DIRECT GN_DIRECT_L GN_DIRECT_L_RAND GN_DIRECT_NOSCAL GN_DIRECT_L_NOSCAL GN_DIRECT_L_RAND_NOSCAL "
        "GN_ORIG_DIRECT GN_ORIG_DIRECT_L GN_CRS2_LM GN_ISRES GN_ESCH GN_MLSL GN_MLSL_LDS").split()] + [
    "pagmo:" + a for a in "cmaes xnes sade de de1220 pso pso_gen sga simulated_annealing gaco bee_colony".split()]

Look = namedtuple("Look", "family color linestyle marker")


def family(name):
    """The family of a registry name (`name` of a comparison's optimizer entry, not its label)."""
    if name == "local-search":
        return "paper"
    if name == "random-search":
        return "baseline"
    if name.startswith("nlopt:"):
        return "nlopt"
    if name.startswith("pagmo:"):
        return "pagmo"
    return "structure"


def looks(optimizers):
    """{label: Look} for `optimizers`, a list of (label, name, encoded) with encoded True for a run
    over an encoding. Within a family the optimizers are ordered by their registry order, the plain
    optimizer before its variants (other settings or an encoding), then by label; the k-th takes
    shade k, and the line style and marker change when the shades are used up."""
    def key(o):
        label, name, encoded = o
        return (KNOWN.index(name) if name in KNOWN else len(KNOWN), name, label != name, encoded, label)

    out = {}
    for f in FAMILIES:
        members = sorted((o for o in optimizers if family(o[1]) == f), key=key)
        shades = PALETTES[f]
        for k, (label, name, _) in enumerate(members):
            out[label] = Look(f, shades[k % len(shades)], LINESTYLES[(k // len(shades)) % len(LINESTYLES)],
                              MARKERS[k % len(MARKERS)])
    return out


def by_family(labels, styles):
    """`labels` grouped by family in FAMILIES order, keeping their order within a family."""
    return [(f, [x for x in labels if styles[x].family == f]) for f in FAMILIES
            if any(styles[x].family == f for x in labels)]
