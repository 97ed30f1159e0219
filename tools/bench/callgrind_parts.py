"""A callgrind file's self costs, by function and by part of the step.

Self costs, not inclusive ones: callgrind_annotate lists an inlined
function once for every source file its code comes from, and a callback
(the force stage's end call, which kicks) makes the inclusive costs count
some code twice, so parts built from inclusive costs summed to more than
the step. A function's self cost is the cost of its own instructions,
inlined code included, counted once; each part is the sum over the
functions whose name matches its pattern, and "other" is what no pattern
claimed.

    python3 callgrind_parts.py CALLGRIND_FILE   # prints each function's self Ir, largest first
"""
import re
import sys

# The parts of a step, in the order they are printed, and the functions
# whose self cost each one is (matched against the demangled name). The
# first pattern that matches wins.
PARTS = [
    ("laws", r"\bcompute_block<|\bcontact_lane<"),
    ("fill", r"\bfill_pair(s|_slots)\b"),
    ("scatter", r"\bscatter_(block|pairs|walls)<"),
    ("walls", r"\bquery_wall|\bsample|\bto_body_frame|\bto_world|PartReach|Shape::|"
              r"\bwall_contacts\b|free_travel"),
    # the loop over the list entries (the reach pass), the pair geometry pass
    # inlined into it (contact_block.h), and the stage's own bookkeeping
    ("gather", r"\bpair_geometry\b|\bthread_stage<|\bcontact_forces<|ContactPass|\bput_reach|\bclear_histor|"
               r"\bopen_sink|\bend_thread_stage|\badd_earlier_spills|\bprepare_stage|"
               r"\bindex_entries|\bbalance_threads|\bsum_body_loads"),
    ("neighbours", r"\bupdate_neighbours|neighbours|CellGrid|\bsearch\b|\bplace_lists|"
                   r"\btag_wall_parts|OwnerChunks|\bsort_by_cell|\bmust_rebuild|\brebuild"),
    ("integrate", r"\bkick_drift|\bkick\b|Leaves|\bdrift"),
]


def self_costs(path):
    """(events, {function name: [self cost of each event]}, {function name:
    [cost of what it calls, each event]}) of a callgrind file: a function's
    inclusive cost is the sum of the two (where it does not call itself)."""
    events, names, costs, called = None, {}, {}, {}
    current, skip_next = None, False
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            if line.startswith("events:"):
                events = line.split(":", 1)[1].split()
                continue
            if line.startswith("fn="):
                current = _name(line[3:].strip(), names)
                costs.setdefault(current, [0] * len(events))
                called.setdefault(current, [0] * len(events))
                continue
            if line.startswith("cfn="):
                _name(line[4:].strip(), names)  # defines the compressed name
                continue
            if line.startswith("calls="):
                skip_next = True  # the next cost line is the call's inclusive cost
                continue
            if not line or not (line[0].isdigit() or line[0] in "+-*"):
                continue
            fields = line.split()[1:]  # the first is the position
            row = called[current] if skip_next else costs[current]
            skip_next = False
            for e, value in enumerate(fields):
                row[e] += int(value)
    return events, costs, called


def _name(spec, names):
    """A compressed "(id) name" or "(id)" => the name."""
    m = re.match(r"\((\d+)\)\s*(.*)", spec)
    if not m:
        return spec
    if m.group(2):
        names[m.group(1)] = m.group(2)
    return names.get(m.group(1), spec)


def parts(costs, n_events, patterns=PARTS):
    """{part: [cost of each event]} for the patterns, and "other"."""
    sums = {name: [0] * n_events for name, _ in patterns}
    sums["other"] = [0] * n_events
    compiled = [(name, re.compile(p)) for name, p in patterns]
    for function, row in costs.items():
        part = next((name for name, rx in compiled if rx.search(function)), "other")
        sums[part] = [a + b for a, b in zip(sums[part], row)]
    return sums


if __name__ == "__main__":
    ev, by_function, _ = self_costs(sys.argv[1])
    ir = ev.index("Ir")
    for fn, row in sorted(by_function.items(), key=lambda kv: -kv[1][ir])[:40]:
        print(f"{row[ir]:>15,}  {fn[:150]}")
