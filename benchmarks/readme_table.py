"""The benchmark table of the docs, rendered from the results of ``make bench``.

``benchmarks/run.py`` calls :func:`write` after the benchmarks, so the numbers
in docs/benchmarks.md between ``<!-- begin: benchmarks -->`` and
``<!-- end: benchmarks -->`` are those of the latest run on this machine, never
typed by hand.
"""

from __future__ import annotations

import json
from pathlib import Path

from biqs.paper.readme import update

#: The page that shows the table.
PAGE = Path(__file__).resolve().parents[1] / "docs" / "benchmarks.md"


def _s(seconds: float) -> str:
    return f"{1000 * seconds:.3g} ms" if seconds < 0.1 else f"{seconds:.3g} s"


def render(results: dict[str, dict]) -> str:
    """The Markdown table of the benchmark results (``name -> JSON of bench_<name>``)."""
    rows = ["| benchmark | biqs | alternative | ratio | accuracy |", "|---|---|---|---|---|"]
    if "impulse" in results:
        r = results["impulse"]
        rows.append(
            f"| impulse responses of {r['designs']:,} random designs ({r['t_end']:g} s, "
            f"{r['steps_per_period']} steps per natural period) | batched RK4: "
            f"{_s(r['biqs_batched_rk4_s'])} (best of 3) | `solve_ivp` (DOP853, rtol 1e-9) per "
            f"design: {_s(r['solve_ivp_dop853_per_design_s'])} | {r['speed_ratio']:.3g}× | every "
            f"metric within {r['worst_metric_difference']:.2g} relative |")
    if "kernel" in results:
        r = results["kernel"]
        rows.append(
            f"| impulse metrics of {r['designs']:,} designs ({r['t_end']:g} s, dt = {r['dt']:g}), "
            f"no histories kept | numba kernel: {r['kernel_one_thread_ms_per_design']:.3g} ms per "
            f"design on one thread, {1e3 * r['kernel_all_threads_s'] / r['designs']:.3g} ms on "
            f"{r['threads']} | batched numpy RK4 (`impulse_response`): "
            f"{r['numpy_ms_per_design']:.3g} ms per design | {r['speed_ratio_one_thread']:.3g}× "
            f"(one thread), {r['speed_ratio_all_threads']:.3g}× (all) | every metric within "
            f"{r['worst_metric_difference']:.2g} relative; compiled once in "
            f"{r['jit_compile_s']:.3g} s, then loaded from the cache in "
            f"{r['jit_cache_load_s']:.2g} s |")
    if "periodic" in results:
        r = results["periodic"]
        rows.append(
            f"| periodic metrics of {r['designs']:,} random designs (HB3, exact model, 200 "
            f"frequencies, swept up and down, refined peaks) | batched over designs: "
            f"{1e3 * r['biqs_batched_per_design_s']:.3g} ms per design (10,000 designs: "
            f"{r['batched_10k_designs_s_extrapolated']:.3g} s on one core) | a loop of "
            f"`frequency_response` calls: {1e3 * r['loop_per_design_s']:.3g} ms per design "
            f"({r['loop_designs']} designs) | {r['speed_ratio']:.3g}× | every metric within "
            f"{r['worst_metric_difference']:.2g} relative; statuses "
            f"{'equal' if r['statuses_equal_on_subset'] else 'DIFFER'} |")
    if "study" in results:
        r = results["study"]["study"]
        o = results["study"].get("overhead", {})
        rows.append(
            f"| a design study of {r['designs']:,} random designs (seven parameters, I = 0.6 N s, "
            f"10 s, dt = 0.005) on {r['workers']} local Dask workers | {r['seconds']:.3g} s "
            f"({r['ms_per_design']:.3g} ms per design, {r['chunks']:,} chunks of "
            f"{r['chunk_size']:,}); peak memory {r['driver_peak_rss_mb']:.0f} MB (study) + "
            f"{max(r['worker_peak_rss_mb']):.0f} MB per worker | | | the engine's own cost "
            f"(store, writes, bookkeeping) on a one-chunk study of {o.get('designs', 0):,} designs: "
            f"{o.get('overhead_ms_per_chunk', float('nan')):.3g} ms |")
    if "optimize" in results:
        r = results["optimize"]
        rows.append(
            f"| the docs' optimisation example (min `max_abs_a2` with `max_abs_u` <= 35 mm, "
            f"differential evolution) | {r['optimize_s']:.3g} s for {r['evaluations']:,} "
            f"evaluations ({r['evaluations_per_s']:,.0f} per second, each population one batch) "
            f"| one design per call: {r['single_design_estimate_s']:.3g} s (estimated) | "
            f"{r['speed_ratio']:.3g}× | best {r['best_max_abs_a2']:.4g} m/s², stroke "
            f"{1e3 * r['best_max_abs_u']:.4g} mm |")
    if "frf" in results:
        r = results["frf"]
        newton = _s(r["biqs_newton_sweep_s"])
        rows.append(
            f"| HB1 curve of the reference design, 1,000 frequencies 0.3–30, `F = 2 cos ωt` | "
            f"Newton sweep: {newton} (best of 5) | `fsolve` per frequency, numerical Jacobian, "
            f"warm-started: {_s(r['fsolve_per_frequency_s'])} | {r['speed_ratio_vs_fsolve']:.3g}× | "
            f"amplitudes within {r['max_relative_difference_vs_fsolve']:.2g} |")
        m = r.get("mousai_hb1")
        if isinstance(m, dict) and "seconds" in m:
            rows.append(
                f"| same curve with [mousai](https://pypi.org/project/mousai/) (`hb_time`, "
                f"relative coordinates, warm-started) | {newton} | {_s(m['seconds'])} | "
                f"{m['speed_ratio_biqs_over_mousai']:.3g}× | mousai's HB1 collocates on 3 time "
                f"points: median {100 * m['median_relative_difference']:.2g} %, at most "
                f"{100 * m['max_relative_difference']:.2g} % (at ω = "
                f"{m['omega_of_max_difference']:.3g}) off the Galerkin HB1 |")
        rows.append(
            f"| same curve, OIA instead of Newton | {_s(r['biqs_oia_sweep_s'])} "
            f"({r['oia_iterations_total']:,} iterations against Newton's "
            f"{r['newton_iterations_total']:,}) | Newton | OIA {r['oia_time_over_newton']:.3g}× "
            f"slower | {r['oia_vs_newton_max_relative_difference']:.2g} |")
        rows.append(f"| same curve by continuation | {r['continuation_points']:,} points, "
                    f"{r['continuation_ms_per_point']:.3g} ms per point | | | |")
        rows.append(f"| same curve with Floquet stability of every point | "
                    f"{_s(r['biqs_newton_sweep_with_floquet_s'])} | | | |")
        st = r.get("stability")
        if isinstance(st, dict):
            rows.append(
                f"| cost of stability in a sweep (HB1 / HB5), Hill's method against RK4 Floquet | "
                f"Hill: {st['hb1_hill_cost_ratio']:.3g}× / {st['hb5_hill_cost_ratio']:.3g}× the "
                f"sweep alone (best of 9 each, taken in turn) | RK4 Floquet: {st['hb1_floquet_cost_ratio']:.3g}× / "
                f"{st['hb5_floquet_cost_ratio']:.3g}× | | multipliers within "
                f"{st['hill_vs_floquet_max_multiplier_difference_hb9']:.2g} (HB9) |")
    if "fold_curve" in results:
        r = results["fold_curve"]
        rows.append(
            f"| fold curve in (ω, F) of a lightly damped design ({r['design']}, HB"
            f"{r['harmonics']}, F = {r['force_range'][0]:g}–{r['force_range'][1]:g}), cusp "
            f"refined | `biqs.fold_curve`: {_s(r['fold_curve_s'])} for "
            f"{r['fold_curve_points']} folds ({r['fold_curve_points_per_s']:.3g} per second) | "
            f"up- and down-sweeps of {r['brute_force_points_per_sweep']:,} frequencies at "
            f"{r['brute_force_sweeps'] // 2} forces: {_s(r['brute_force_s'])} | "
            f"{r['speed_ratio']:.3g}× | the sweeps' jumps within "
            f"{r['brute_force_max_fold_error']:.2g} rad/s of the folds (half their spacing), "
            f"their onset {r['brute_force_onset_error']:.2g} above the cusp "
            f"F = {r['cusp_force']:.6g} |")
    if "hb_orders" in results:
        r = results["hb_orders"]
        orders = r["orders"]
        cells = ", ".join(f"N = {k[2:]}: {v['speed_ratio']:.3g}×" for k, v in orders.items())
        worst = max(v["max_relative_difference"] for v in orders.values())
        rows.append(
            f"| HB sweeps of orders 1–7, reference curve (Taylor form, 1,000 frequencies) | "
            f"{', '.join(_s(v['biqs_sweep_s']) for v in orders.values())} (best of 3) | "
            f"sequential numpy Newton, analytic Jacobian, warm-started: "
            f"{', '.join(_s(v['baseline_s']) for v in orders.values())} | {cells} | "
            f"amplitudes within {worst:.2g} |")
        st = r["stability"]
        taylor = [k for k in ("hb1", "hb3", "hb5", "hb7") if k in st]
        rows.append(
            "| cost of Hill stability in a sweep (Taylor form, compiled sweep: "
            + " / ".join(k.upper() for k in taylor) + "; exact form: HB5"
            + (", and the API's default `harmonics=\"auto\"`" if "exact_hbauto" in st else "")
            + ") | "
            + " / ".join(f"{st[k]['hill_cost_ratio']:.3g}×" for k in taylor)
            + f"; exact: {st['exact_hb5']['hill_cost_ratio']:.3g}×"
            + (f" / {st['exact_hbauto']['hill_cost_ratio']:.3g}×" if "exact_hbauto" in st
               else "")
            + " the sweep alone (best of 9 each, taken in turn) | | | |")
        rows.append(
            "| Hill's exponents along the curve (HB5 / HB7): followed orbit to orbit | "
            + " / ".join(_s(st[k]["followed_s"]) for k in ("hb5", "hb7"))
            + " | every orbit's Hill problem decomposed in full: "
            + " / ".join(_s(st[k]["full_decomposition_s"]) for k in ("hb5", "hb7"))
            + " | " + " / ".join(f"{st[k]['followed_speed_ratio']:.3g}×" for k in ("hb5", "hb7"))
            + " | exponents within "
            + f"{max(st[k]['followed_max_difference'] for k in ('hb5', 'hb7')):.2g} |")
        a = r["auto"]
        rows.append(
            f"| `harmonics=\"auto\"` on the exact form's reference curve (1,000 frequencies) | "
            f"{_s(a['auto_s'])}: N = {a['harmonics']}, M = {a['samples']} | one sweep at that "
            f"order: {_s(a['single_sweep_s'])} | auto costs {a['auto_cost_ratio']:.3g}× the "
            f"sweep | the same curve |")
    if "explorer" in results:
        r = results["explorer"]
        cells = []
        for c in r["compute"]:
            order = "auto" if c["harmonics"] == "auto" else f"HB{c['harmonics']}"
            browser = [b for b in r["browser"] if str(b["harmonics"]) == str(c["harmonics"])]
            trip = f", browser round trip {_s(browser[0]['median_s'])}" if browser else ""
            chosen = f" (chose N = {c['order']})" if c["harmonics"] == "auto" else ""
            cells.append(f"{order}{chosen}: {_s(c['median_s'])}{trip}")
        rows.append(
            "| `biqs explore`: update after one parameter change (HB over 300 frequencies with "
            "Hill stability and the SMD, a 10 s impulse response, its SRS; median of 5) | "
            + "; ".join(cells) + " | | | target 0.5 s |")
    if "fit" in results:
        r = results["fit"]
        worst = max(abs(v) for v in r["error_in_std"].values())
        rows.append(
            f"| `biqs.fit`: {len(r['free'])} parameters ({', '.join(r['free'])}) of the exact BIQS "
            f"from a 10 s impact test at 1 kHz ({len(r['channels'])} channels; {r['screened']} "
            f"Sobol points screened, {r['local_searches']} local searches) | {_s(r['fit_s'])} | "
            f"scipy least_squares, one impulse response per residual: {_s(r['alternative_s'])} "
            f"from one start, {_s(r['alternative_with_multistart_s'])} with the same multi-start "
            f"| {r['alternative_with_multistart_s'] / r['fit_s']:.3g}× (same search) | every estimate within {worst:.2g} standard errors of "
            "the truth |")
    if "reproduce" in results:
        r = results["reproduce"]
        figures = {k: v for k, v in r["seconds"].items() if k.startswith("fig")}
        slowest = max(figures, key=figures.get)
        rows.append(
            f"| `make reproduce` after installation: {len(figures)} figures, their data, the "
            f"claims | {r['total_seconds']:.3g} s (Fig. {int(slowest[3:])}: "
            f"{figures[slowest]:.2g} s, claims: {r['seconds'].get('claims', 0):.2g} s) | | | |")
    return "\n".join(rows)


def write(out: Path, page: Path = PAGE) -> None:
    """Rewrite the benchmark table of ``page`` from every ``out/*.json`` there is."""
    results = {p.stem: json.loads(p.read_text()) for p in sorted(out.glob("*.json"))}
    page.write_text(update(page.read_text(), {"benchmarks": render(results)}))
