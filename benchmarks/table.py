"""The table ``make bench`` prints and writes into the README, from a run's results."""
from __future__ import annotations

from refined import render_refined

__all__ = ["render", "status"]


def status(ok: bool | None) -> str:
    return "-" if ok is None else ("MET" if ok else "MISSED")


def _head(res: dict, row, paper_call_us: float) -> None:
    c = res.get("controller")
    if c:
        row("controller step [µs/call]", f"{c['fast_us']:.1f}", f"{c['augmented_us']:.0f} aug",
            f"{c['ratio_augmented_over_fast']:.0f}x",
            f"<= 20 µs, >= 100x: {status(c['fast_us'] <= 20 and c['ratio_augmented_over_fast'] >= 100)}"
            f"  (paper: {paper_call_us:.0f} µs)")
        row("  vs numpy structured path [µs/call]", f"{c['fast_us']:.1f}", f"{c['structured_us']:.1f} str",
            f"{c['ratio_structured_over_fast']:.1f}x",
            f"max |Δu|/max(1,|u|) = {c['max_rel_du_fast_vs_structured']:.1e}")
    i = res.get("integrator")
    if i:
        row("plant integration [µs/sample interval]", f"{i['fast_us']:.1f}", f"{i['python_us']:.1f} py",
            f"{i['ratio_python_over_fast']:.1f}x", f"Jx rel diff {i['rel_dJx_fast_vs_python']:.1e}")
    w = res.get("whole_run")
    if w:
        for name, v in w.items():
            tgt = f"<= 0.25 s: {status(v['fast_s'] <= 0.25)}"
            row(f"single_friction run, {name} [s]", f"{v['fast_s']:.3f}", f"{v['reference_s']:.3f} ref",
                f"{v['ratio']:.1f}x", tgt)


def _accuracy(res: dict, row) -> None:
    a = res.get("accuracy")
    if a:
        for r in a["rows"]:
            extra = ""
            if "rel_dJx_python_integrator" in r:
                extra = f"  vs py integ {r['rel_dJx_python_integrator']:.0e}"
            if "rel_dJx_structured_controller" in r:
                extra += f", vs str ctrl {r['rel_dJx_structured_controller']:.0e}"
            row(f"Jx {r['scenario']}/{r['controller']} (x16 subst.)", f"{r['Jx']:.6f}", f"{r['Jx_x16']:.6f}",
                f"{r['rel_err']:.0e}", f"<= 1e-4: {status(r['rel_err'] <= 1e-4)}{extra}")


def _processes(res: dict, row) -> None:
    p = res.get("cli")
    if p:
        if "help_s" in p:
            row("drillctl --help / validate (process) [s]", f"{p['help_s']:.2f}", f"{p['validate_s']:.2f} val",
                "", f"<= 0.3 s each: {status(p['help_s'] <= 0.3)} / {status(p['validate_s'] <= 0.3)}; "
                f"start-up (--version) {p['version_s']:.2f} s")
    if res.get("latency"):
        from latency import rows as latency_rows  # benchmarks/latency.py

        latency_rows(res["latency"], row, status)
    s = res.get("sweep")
    if s:
        for j in (1, 2):
            v = s[f"jobs{j}"]
            row(f"sweep, {j} worker(s) [points/s]", f"{v['points_per_s_steady']:.2f}", "", "",
                f"steady (warm pool); drillctl sweep end to end {v['points_per_s_end_to_end']:.2f} pts/s "
                f"({s['points']} pts in {v['drillctl_sweep_wall_s']:.1f} s)")
        row("sweep, 2 vs 1 workers", "", "", f"{s['ratio_end_to_end']:.2f}x",
            f">= 1.6x end to end: {status(s['ratio_end_to_end'] >= 1.6)}; steady (warm pool) "
            f"{s['ratio_steady']:.2f}x; machine ceiling now {s['machine_two_process_ratio']:.2f}x")


def _paper(res: dict, row) -> None:
    m = res.get("paper")
    if m:
        row("make paper (process) [s]", f"{m['wall_s']:.1f}", "", "", f"<= 300 s: {status(m['wall_s'] <= 300)}")
        if "sweeps_wall_s" in m:
            if "sweeps_jobs1_wall_s" in m:
                row("make sweeps JOBS=2 (every sweep) [s]", f"{m['sweeps_wall_s']:.1f}",
                    f"{m['sweeps_jobs1_wall_s']:.1f} JOBS=1", f"{m['sweeps_ratio_jobs2']:.2f}x",
                    f"paper + sweeps {m['wall_s'] + m['sweeps_wall_s']:.1f} s")
            else:
                row("make sweeps JOBS=2 (every sweep) [s]", f"{m['sweeps_wall_s']:.1f}", "", "",
                    f"paper + sweeps {m['wall_s'] + m['sweeps_wall_s']:.1f} s")
    jt = res.get("jit")
    if jt:
        row("numba first start: compile [s]", f"{jt['jit_compile_s']:.1f}", "", "",
            f"warm start: import numba + load the cache {jt['cache_load_s']:.2f} s "
            f"(import numba alone {jt['numba_import_s'] or float('nan'):.2f} s)")


def render(res: dict, paper_call_us: float) -> str:
    """The benchmark table of a run's results ``res`` (as written to latest.json)."""
    lines: list[str] = []
    row = lambda *c: lines.append(f"{c[0]:<44} {c[1]:>12} {c[2]:>14} {c[3]:>9}  {c[4]}")
    row("benchmark (median)", "shipped", "baseline", "ratio", "target")
    lines.append("-" * 100)
    _head(res, row, paper_call_us)
    _accuracy(res, row)
    _processes(res, row)
    _paper(res, row)
    render_refined(res, row)
    from reproduce import reproduce_row
    reproduce_row(res, row)
    lines.append("-" * 100)
    mach = res["machine"]
    lines.append(f"{mach['cpus']} CPUs, {mach['platform']}, python {mach['python']}, numpy {mach['numpy']}, "
                 f"numba {mach['numba']}; load average {mach['load_before']} -> {res['load_after']}")
    return "\n".join(lines)
