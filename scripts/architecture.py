#!/usr/bin/env python3
"""Measure the runtime crate's architecture: import cycles between modules, arrows that run back
up the layers, the largest non-test files, and the number of copies of each shared algorithm.

    python3 scripts/architecture.py [ROOT]        # ROOT defaults to the repository

Layers, lowest first (an arrow may only point down or sideways within a layer, and the two
models may not import each other except `finite -> small` for the small-amplitude start of the
finite-Delta Newton solves and its shared vocabulary):
  0 shared numerics: error, params, sampling, linalg, integrator, run, modal, units
  1 small-amplitude model (small/)
  2 finite-amplitude model (finite/)
  3 claims registry (claims/)

Written with the standard library only (a fresh machine has Python 3.11), so anyone can run it.
`cargo modules` would need an extra cargo install and does not count algorithm copies.
"""
import re
import sys
from pathlib import Path

SHARED = {"error", "params", "sampling", "linalg", "integrator", "dop853_tableau", "run",
          "modal", "units", "lib"}
# Before the small/ folder existed, the small-amplitude modules sat at the crate root.
SMALL_LEGACY = {"matrices", "statics", "stability", "dynamics", "moderate", "fields",
                "convergence"}

# Algorithms that must exist once: (name, regex counted over non-test code).
ALGORITHMS = [
    ("symmetric eigen-solve", r"SymmetricEigen::try_new|\.symmetric_eigen\(\)"),
    ("Cholesky reduction of a pencil", r"\.l\(\)\s*\.try_inverse\(\)|solve_lower_triangular\(k\)|solve_lower_triangular\(&kr\)"),
    ("tangent basis of a constraint", r"fn tangent_basis|fn orthogonal_complement"),
    ("sheet-inside-the-chamber check", r"fn inside_the_chamber"),
    ("log-spaced grid", r"fn logspace\b"),
    ("event loop (t_p / first maximum)", r"fn bracketed|potential_rate\(&start|bending_rate\(&cur\.q"),
    ("Brent stopping rule for events", r"impl roots::Convergency<f64> for RootTolerance"),
]


def module_of(path: Path, src: Path) -> str:
    rel = path.relative_to(src).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "mod":
        parts = parts[:-1]
    return "::".join(parts) if parts else "lib"


def layer(module: str) -> int:
    top = module.split("::")[0]
    if top in SHARED:
        return 0
    if top == "small" or top in SMALL_LEGACY:
        return 1
    if top == "finite":
        return 2
    if top == "claims":
        return 3
    return 0


def non_test(text: str) -> str:
    """The code before the test module, without comments (doc links are not imports)."""
    cut = re.search(r"^#\[cfg\(test\)\]\s*\nmod tests", text, re.M)
    code = text[: cut.start()] if cut else text
    return "\n".join(l for l in code.splitlines() if not l.lstrip().startswith("//"))


def resolve(module: str, path: str, known: set) -> str | None:
    """The longest known module prefix of `crate::a::b::c` (relative to `module` for super)."""
    parts = path.split("::")
    if parts[0] == "crate":
        parts = parts[1:]
    elif parts[0] == "super":
        base = module.split("::")
        while parts and parts[0] == "super":
            base = base[:-1]
            parts = parts[1:]
        parts = base + parts
    else:
        return None
    for k in range(len(parts), 0, -1):
        cand = "::".join(parts[:k])
        if cand in known:
            return cand
    return None


def main() -> None:
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(__file__).resolve().parent.parent
    src = root / "runtime" / "src"
    files = [p for p in src.rglob("*.rs") if "generated" not in p.parts]
    texts = {module_of(p, src): (p, non_test(p.read_text())) for p in files}
    known = set(texts)
    edges = set()
    for mod, (_, text) in texts.items():
        for m in re.finditer(r"\b((?:crate|super)(?:::\w+)+)", text):
            target = resolve(mod, m.group(1), known)
            if target and target != mod and not mod.startswith(target + "::") \
                    and not target.startswith(mod + "::"):
                edges.add((mod, target))

    # Cycles: strongly connected components of the module graph (Tarjan).
    graph = {m: sorted(t for s, t in edges if s == m) for m in known}
    index, low, stack, on, comps = {}, {}, [], set(), []

    def strong(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                comps.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(known):
        if v not in index:
            strong(v)

    def allowed_up(s, t):
        return layer(s) == 2 and layer(t) == 1  # finite -> small: the Delta -> 0 start
    back = sorted((s, t) for s, t in edges if layer(t) > layer(s))
    cross = sorted((s, t) for s, t in edges if allowed_up(t, s) or allowed_up(s, t))

    print(f"modules: {len(known)}, import edges: {len(edges)}")
    print(f"import cycles: {len(comps)}")
    for c in comps:
        print("  cycle: " + " <-> ".join(c))
    print(f"arrows up the layers: {len(back)}")
    for s, t in back:
        print(f"  {s} -> {t}")
    print(f"finite -> small arrows (allowed: the small-amplitude start): "
          f"{sum(1 for s, t in cross if layer(s) == 2)}")
    sizes = sorted(((len(t.splitlines()), str(p.relative_to(root))) for p, t in texts.values()),
                   reverse=True)
    print("largest non-test files:")
    for n, p in sizes[:5]:
        print(f"  {n:5d}  {p}")
    print("copies of each algorithm in runtime/, src/, benches/ (1 is the target; the claims'")
    print("own eigen-solve in claims/mat.rs is MAT-5's independent route):")
    everywhere = [(p, non_test(p.read_text())) for d in ("runtime/src", "src", "benches")
                  for p in (root / d).rglob("*.rs") if "generated" not in p.parts]
    for name, pattern in ALGORITHMS:
        where = [str(p.relative_to(root)) for p, t in everywhere if re.search(pattern, t)]
        count = sum(len(re.findall(pattern, t)) for _, t in everywhere)
        print(f"  {count}  {name}: {', '.join(sorted(where))}")


if __name__ == "__main__":
    main()
