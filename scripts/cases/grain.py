"""golden/cases/grain.json: the seeded generator of src/geometry/grain.rs (the cases only choose
seeds and parameters; tests/golden.rs checks the analytic ones: a single nucleus gives the whole
5 x 5 x 5 volume)."""

from .collect import File


def gen_grain():
    f = File("grain")
    ballast_a = ["3/80", "1/20"]  # 37.5-50 mm, in metres

    def g(cid, seed, note, **params):
        case = {"id": cid, "op": "grain", "seed": seed, "note": note}
        if params:
            case["params"] = params
        f.add(case)

    for s in range(1, 13):
        g(f"grain-default-{s}", s, "default parameters (l_min 1 in the 5 x 5 x 5 volume)")
    for s in range(100, 116):
        g(f"grain-ballast-a-{s}", s, "ballast A: sieve size graded in [37.5, 50] mm (metres)",
          grading=ballast_a)
    aspects = [[1, "4/5", "3/5"], [1, 1, "1/2"], ["3/2", 1, 1], ["1/2", "1/2", 1],
               [2, 1, "1/2"], [1, "9/10", "4/5"]]
    for i, sc in enumerate(aspects):
        for s in (200 + 2 * i, 201 + 2 * i):
            g(f"grain-aspect-{i}-{s}", s, f"ballast A with per-axis scale {sc} before rotation",
              grading=ballast_a, scale=sc)
    for lm in ["4/5", "6/5", "3/2", 2, "5/2"]:
        for s in (300, 301):
            name = str(lm).replace("/", "_")
            g(f"grain-lmin-{name}-{s}", s, f"l_min {lm}: fewer, larger cells as l_min grows",
              l_min=lm, grading=ballast_a)
    for s in ["18446744073709551615", "9223372036854775808", "12345678901234567890"]:
        g(f"grain-bigseed-{s[:6]}", s, "a seed beyond 2^53, written as a string")
    for n in (2, 3, 5, 10):
        g(f"grain-few-nuclei-{n}", 42, f"max_nuclei {n}: a cell of only {n} nuclei", max_nuclei=n)
    g("grain-single-nucleus", 7, "max_nuclei 1: the whole 5 x 5 x 5 volume; expect: volume 125",
      max_nuclei=1)
    g("grain-no-rejections", 7,
      "max_rejections 0: no candidate is ever accepted, the whole volume scaled by (1, 2, 3); "
      "expect: volume 750", max_rejections=0, scale=[1, 2, 3])
    g("grain-single-graded", 9,
      "a rotated cube of side 5, graded: its sieve size is drawn in [1, 2]; expect: cube",
      max_nuclei=1, grading=[1, 2])
    return f
