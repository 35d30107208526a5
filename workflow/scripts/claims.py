"""The claims of MODEL.md §9, each evaluated from the datasets: results/claims.md and claims.json.

Every claim is split into checks that turn the paper's words into numbers (thresholds in
config.yaml, analysis.claims). A claim is "reproduced" when every check passes, "not reproduced"
when none does, and "partly reproduced" otherwise; the numbers are always printed beside it.
"""
import json

import numpy as np
import xarray as xr
from scipy.stats import spearmanr

import studylib

studylib.redirect_log(snakemake)
thr = dict(snakemake.params.thresholds)
bed_ds = xr.open_dataset(snakemake.input.bed_elevation).load()
ex = xr.open_dataset(snakemake.input.existence_density).load()
st = xr.open_dataset(snakemake.input.saltation_statistics).load().sel(flow="clear_water")
pdf = xr.open_dataset(snakemake.input.velocity_pdfs).load().sel(flow="clear_water")
d = float(st.attrs["grain_diameter"])
BEDS = [str(b) for b in st["bed_model"].values]
TAU = st["shields"].values


def check(text, passed, **numbers):
    return {"check": text, "passed": bool(passed), "numbers": {k: _num(v) for k, v in numbers.items()}}


def _num(v):
    if isinstance(v, (list, tuple, np.ndarray)):
        return [_num(x) for x in v]
    if isinstance(v, (np.floating, float)):
        return None if not np.isfinite(v) else round(float(v), 6)
    if isinstance(v, (np.integer, int)):
        return int(v)
    return v


def verdict(checks):
    passed = sum(c["passed"] for c in checks)
    if passed == len(checks):
        return "reproduced"
    return "not reproduced" if passed == 0 else "partly reproduced"


def rho(x, y):
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 3 or np.ptp(y[ok]) == 0:
        return float("nan")
    return float(spearmanr(x[ok], y[ok]).statistic)


def significant(diff, se_a, se_b, k=2.0):
    """diff exceeds k combined standard errors (NaN SE, e.g. one seed, counts as not significant)."""
    comb = np.sqrt(se_a ** 2 + se_b ** 2)
    return bool(np.isfinite(comb) and diff > k * comb)


claims = []

# --- 1. Figs. 4-5 ---------------------------------------------------------------------------
y = bed_ds["elevation"].values
sigma = float(bed_ds["normal_std"])
dev = bed_ds["deviation_from_normal"].values
dev_se = bed_ds["deviation_from_normal_se"].values
peak_n = 1 / (sigma * np.sqrt(2 * np.pi))
centre = np.abs(y) <= 0.5 * sigma
sides = (np.abs(y) >= sigma) & (np.abs(y) <= 2 * sigma)
dev_c, dev_s = dev[centre].mean(), dev[sides].mean()
se_c = np.sqrt(np.sum(dev_se[centre] ** 2)) / centre.sum()
se_s = np.sqrt(np.sum(dev_se[sides] ** 2)) / sides.sum()
max_rel = np.nanmax(np.abs(dev)) / peak_n
std = float(bed_ds["elevation_std"])
claims.append(dict(
    id=1, figures="4, 5",
    statement="The irregular bed heights follow N(0, d/3) closely, a little lower near the peak and a little higher on both sides.",
    checks=[
        check(f"close to N(0, d/3): largest |deviation| <= {thr['similar_relative']:.0%} of the normal peak density",
              max_rel <= thr["similar_relative"], max_abs_deviation_over_normal_peak=max_rel,
              sample_std_over_d=std / d, normal_std_over_d=sigma / d),
        check("lower than the normal near the peak (|y| <= sigma/2): mean deviation < -2 SE",
              dev_c < -2 * se_c, mean_deviation_times_d=dev_c * d, se_times_d=se_c * d),
        check("higher than the normal on both sides (sigma <= |y| <= 2 sigma): mean deviation > 2 SE",
              dev_s > 2 * se_s, mean_deviation_times_d=dev_s * d, se_times_d=se_s * d),
    ],
    note=(f"{int(bed_ds['grains_per_bed'].sum())} grains from {bed_ds.sizes['bed_sample']} beds. The engine's reading of "
          "eq. (1) (candidate from N(0, sigma_d), accepted under the repose condition) gives a narrower distribution than "
          "N(0, d/3): the accept step pulls each grain towards its neighbour."),
))

# --- 2. Fig. 7 ------------------------------------------------------------------------------
def case(cid):
    return ex.sel(calibration_case=cid)


def ex_numbers(cid):
    c = case(cid)
    return dict(centroid_over_d=float(c["centroid"]) / d, centroid_se_over_d=float(c["centroid_se"]) / d,
                peak_height_over_d=float(c["peak_height"]) / d, near_bed_ratio=float(c["near_bed_ratio"]),
                rise_width_over_d=float(c["rise_width"]) / d)


ids = [str(i) for i in ex["calibration_case"].values]
ts7 = next(i for i in ids if i.startswith("temporarily_set") and i.endswith("e0.70-f0.40"))
rg7 = next(i for i in ids if i.startswith("regular") and i.endswith("e0.70-f0.40"))
ir7 = next(i for i in ids if i.startswith("irregular") and i.endswith("e0.70-f0.40"))
ir55 = next(i for i in ids if i.startswith("irregular") and i.endswith("e0.55-f0.40"))
r_ts, r_rg = float(case(ts7)["near_bed_ratio"]), float(case(rg7)["near_bed_ratio"])
dc = float(case(rg7)["centroid"] - case(ts7)["centroid"])
claims.append(dict(
    id=2, figures="7",
    statement="tau* = 0.23, e = 0.7, f = 0.4: the regular bed reproduces the sharp drop of the existence density near the bed; "
              "the temporarily-set bed does not; the temporarily-set density's centroid is lower.",
    checks=[
        check(f"regular bed: sharp drop, density {thr['sharp_drop_ratio']:g} x peak or less just above its lowest level",
              r_rg < thr["sharp_drop_ratio"], **{f"regular_{k}": v for k, v in ex_numbers(rg7).items()}),
        check("temporarily-set bed: no sharp drop (near-bed density at least that fraction of its peak)",
              r_ts >= thr["sharp_drop_ratio"], **{f"temporarily_set_{k}": v for k, v in ex_numbers(ts7).items()}),
        check("temporarily-set centroid lower than the regular one by more than 2 combined SE",
              significant(dc, float(case(rg7)["centroid_se"]), float(case(ts7)["centroid_se"])),
              centroid_difference_over_d=dc / d),
    ],
    note=("'Sharp drop' is read as: below an elevated peak the density falls to a small fraction of the peak at the lowest "
          "heights the grains reach (near_bed_ratio = mean density in the band just above the 1 % height quantile over the "
          "peak density). The experimental profile of the paper is not available, so only the shapes are compared."),
))

# --- 3. Fig. 8 ------------------------------------------------------------------------------
c_rg, c_ir7, c_ir55 = (float(case(i)["centroid"]) for i in (rg7, ir7, ir55))
s_rg, s_ir7, s_ir55 = (float(case(i)["centroid_se"]) for i in (rg7, ir7, ir55))
gap55 = abs(c_ir55 - c_rg) / c_rg
p_rg = case(rg7)["existence_density"].values
l1 = {i: float(np.nansum(np.abs(case(i)["existence_density"].values - p_rg)) * float(ex["height"].attrs["bin_width"]))
      for i in (ir7, ir55)}
claims.append(dict(
    id=3, figures="8",
    statement="At the same coefficients the irregular bed's existence-density centroid is higher than the regular bed's; "
              "lowering e by about 0.15 makes them nearly equivalent.",
    checks=[
        check("irregular (0.7, 0.4) centroid above regular (0.7, 0.4) by more than 2 combined SE",
              significant(c_ir7 - c_rg, s_ir7, s_rg), regular_centroid_over_d=c_rg / d, regular_se_over_d=s_rg / d,
              irregular_e070_centroid_over_d=c_ir7 / d, irregular_e070_se_over_d=s_ir7 / d),
        check(f"irregular (0.55, 0.4) centroid within {thr['similar_relative']:.0%} of the regular one and closer than at e = 0.7",
              gap55 <= thr["similar_relative"] and abs(c_ir55 - c_rg) < abs(c_ir7 - c_rg),
              irregular_e055_centroid_over_d=c_ir55 / d, irregular_e055_se_over_d=s_ir55 / d,
              relative_centroid_gap_e055=gap55, relative_centroid_gap_e070=abs(c_ir7 - c_rg) / c_rg,
              l1_distance_to_regular_e070=l1[ir7], l1_distance_to_regular_e055=l1[ir55]),
    ],
))

# --- 4. Fig. 9 ------------------------------------------------------------------------------
u_in, u_out = st["impact_velocity_u"], st["rebound_velocity_u"]
v_in, v_out = -st["impact_velocity_v"], st["rebound_velocity_v"]
ok_u = (u_in > u_out).values
ok_v = (v_out > v_in).values


def spread(da):
    """Relative spread between bed models at each tau*: (max - min) / mean."""
    return ((da.max("bed_model") - da.min("bed_model")) / da.mean("bed_model")).values


sp = {k: spread(v) for k, v in dict(u_in=u_in, u_out=u_out, v_in=v_in, v_out=v_out).items()}
claims.append(dict(
    id=4, figures="9",
    statement="For every bed model the horizontal velocity before a bed contact exceeds that after it, and the vertical velocity "
              "after exceeds that before; the differences between bed models are larger after the contact than before it.",
    checks=[
        check("u_in > u_out at every (bed model, tau*)", ok_u.all(), points_passing=int(ok_u.sum()), points=int(ok_u.size),
              **{f"u_in_over_u_out_{b}": (u_in / u_out).sel(bed_model=b).values for b in BEDS}),
        check("v_out > |v_in| at every (bed model, tau*)", ok_v.all(), points_passing=int(ok_v.sum()), points=int(ok_v.size),
              **{f"v_out_over_abs_v_in_{b}": (v_out / v_in).sel(bed_model=b).values for b in BEDS}),
        check("spread between bed models larger after than before the contact (median over tau*), horizontal",
              np.nanmedian(sp["u_out"]) > np.nanmedian(sp["u_in"]), relative_spread_u_in=sp["u_in"], relative_spread_u_out=sp["u_out"]),
        check("spread between bed models larger after than before the contact (median over tau*), vertical",
              np.nanmedian(sp["v_out"]) > np.nanmedian(sp["v_in"]), relative_spread_v_in=sp["v_in"], relative_spread_v_out=sp["v_out"]),
    ],
    note=("'Before' = the velocity just before the landing contact of a saltation (u_in, v_in); 'after' = just after its "
          "take-off contact (u_out, v_out); means over group-stage saltations. Shields numbers: " + ", ".join(f"{t:g}" for t in TAU)),
))

# --- 5. Fig. 10 -----------------------------------------------------------------------------
L = st["saltation_length"]
spread_L = spread(L)
claims.append(dict(
    id=5, figures="10",
    statement="Mean saltation length: no marked difference between the bed models.",
    checks=[
        check(f"relative spread (max - min) / mean between bed models <= {thr['marked_difference_relative']:.0%} at every tau*",
              np.all(spread_L <= thr["marked_difference_relative"]), shields=TAU, relative_spread=spread_L,
              **{f"length_over_d_{b}": L.sel(bed_model=b).values / d for b in BEDS}),
    ],
    note="Clear-water results; the paper's Fig. 10 is corrected by the mixed-flow ratio of Fig. 12 (not yet available).",
))

# --- 6. Fig. 11 -----------------------------------------------------------------------------
H = st["saltation_height"]
h_ts, h_rg, h_ir = (H.sel(bed_model=b).values for b in ("temporarily_set", "regular", "irregular"))
n_small = max(1, int(np.ceil(len(TAU) / 3)))
small, large = slice(0, n_small), slice(len(TAU) - n_small, len(TAU))
gap = np.abs(h_rg - h_ts) / (0.5 * (h_rg + h_ts))
spread_H = spread(H)
claims.append(dict(
    id=6, figures="11",
    statement="Mean saltation height: regular ~ temporarily set at small tau*, with a gap that grows with tau*; irregular lower "
              "at small tau*; all three approach each other as tau* grows.",
    checks=[
        check(f"regular and temporarily set within {thr['similar_relative']:.0%} at the small tau* ({', '.join(f'{t:g}' for t in TAU[small])})",
              np.all(gap[small] <= thr["similar_relative"]), relative_gap=gap,
              **{f"height_over_d_{b}": H.sel(bed_model=b).values / d for b in BEDS}),
        check(f"the regular / temporarily-set gap grows with tau* (Spearman rho >= {thr['trend_rank_correlation']})",
              rho(TAU, gap) >= thr["trend_rank_correlation"], spearman_rho=rho(TAU, gap)),
        check("irregular lower than both others at the small tau*",
              np.all((h_ir[small] < h_rg[small]) & (h_ir[small] < h_ts[small])),
              irregular_minus_min_other_over_d=(h_ir - np.minimum(h_rg, h_ts)) / d),
        check("the three approach each other: spread between bed models smaller at the large tau* than at the small tau*",
              np.nanmean(spread_H[large]) < np.nanmean(spread_H[small]), relative_spread=spread_H,
              mean_spread_small=np.nanmean(spread_H[small]), mean_spread_large=np.nanmean(spread_H[large])),
    ],
    note=(f"'Small tau*' = the lowest {n_small} and 'large' the highest {n_small} Shields numbers of the sweep. Clear water, "
          "without the mixed-flow correction of the paper's Fig. 11."),
))

# --- 7. Fig. 13 -----------------------------------------------------------------------------
checks7 = []
trend = {}
for bed in BEDS:
    for contact in ("impact", "rebound"):
        s = pdf.sel(bed_model=bed, contact=contact)
        trend[(bed, contact)] = dict(peak=s["peak_density"].values, mode=s["mode"].values, mean=s["mean_speed"].values,
                                     rho_peak=rho(TAU, s["peak_density"].values), rho_mode=rho(TAU, s["mode"].values),
                                     rho_mean=rho(TAU, s["mean_speed"].values))
for bed in ("irregular", "regular"):
    for contact in ("impact", "rebound"):
        t = trend[(bed, contact)]
        checks7.append(check(f"{bed}, {contact}: peak lowers (rho <= -{thr['trend_rank_correlation']}) and moves to larger "
                             f"speeds (rho of the mode >= {thr['trend_rank_correlation']}) as tau* grows",
                             t["rho_peak"] <= -thr["trend_rank_correlation"] and t["rho_mode"] >= thr["trend_rank_correlation"],
                             rho_peak=t["rho_peak"], rho_mode=t["rho_mode"], rho_mean_speed=t["rho_mean"],
                             peak_density=t["peak"], mode_m_per_s=t["mode"]))


def rel_range(a):
    a = np.asarray(a, float)
    return float(np.nanmax(a) - np.nanmin(a)) / float(np.nanmean(a))


for contact in ("impact", "rebound"):
    t = trend[("temporarily_set", contact)]
    ti = trend[("irregular", contact)]
    checks7.append(check(f"temporarily set, {contact}: hardly changes with tau* (relative range of peak and mode <= "
                         f"{thr['unchanged_relative']:.0%})",
                         rel_range(t["peak"]) <= thr["unchanged_relative"] and rel_range(t["mode"]) <= thr["unchanged_relative"],
                         relative_range_peak=rel_range(t["peak"]), relative_range_mode=rel_range(t["mode"]),
                         irregular_relative_range_peak=rel_range(ti["peak"]), irregular_relative_range_mode=rel_range(ti["mode"]),
                         rho_peak=t["rho_peak"], rho_mode=t["rho_mode"]))
claims.append(dict(
    id=7, figures="13",
    statement="PDFs of the vertical velocity before and after contact: for the irregular and regular beds the peak lowers and "
              "moves to larger speeds as tau* grows; the temporarily-set bed hardly changes with tau*.",
    checks=checks7,
    note=("Speeds in m/s (not scaled by u*); peak and mode of the contact-pooled PDF smoothed with a Gaussian of "
          f"{float(pdf.attrs['mode_smoothing_bins']):g} bins; trends over all Shields numbers "
          + ", ".join(f"{t:g}" for t in TAU) + "."),
))

for c in claims:
    c["verdict"] = verdict(c["checks"])

# --- the model's low-tau* regime and the statistical quality of the plotted numbers ---------------
low = {b: dict(shields=TAU, saltations=st["saltations_total"].sel(bed_model=b).values,
               micro_hop_fraction=st["micro_hop_fraction"].sel(bed_model=b).values,
               deposition_per_contact=st["deposition_per_contact"].sel(bed_model=b).values,
               converged_runs=st["converged_per_seed"].sel(bed_model=b).sum("seed").values)
       for b in BEDS}
quality = {}
for name in ("saltation_length", "saltation_height"):
    rel = (st[name + "_se"] / st[name]).values
    quality[name] = {b: rel[i] for i, b in enumerate(BEDS)}
contacts = {f"{b}/{c}": pdf["n_contacts"].sel(bed_model=b, contact=c).values for b in BEDS for c in ("impact", "rebound")}
few = [(b, float(t)) for b in BEDS for t, n in zip(TAU, low[b]["saltations"]) if n < thr["min_saltations"]]
# --- the mixed flow (MODEL.md §8): how strongly the grains slow the flow, how the ratio moves ----
mx = xr.open_dataset(snakemake.input.mixed_flow_correction).load()
MX_TAU = mx["shields"].values
mixed = {}
for b in BEDS:
    row = {"shields": MX_TAU}
    for level in (1.0, 2.0):
        u_m = mx["flow_velocity_mixed"].sel(bed_model=b).interp(height=level * d).values
        u_c = mx["flow_velocity_clear"].sel(bed_model=b).interp(height=level * d).values
        row[f"velocity_ratio_at_{level:g}d"] = u_m / u_c
    for name in ("fluid_bed_shear_fraction", "ratio_saltation_length", "ratio_saltation_height",
                 "ratio_impact_velocity_u", "ratio_rebound_velocity_v"):
        row[name] = mx[name].sel(bed_model=b).values
        row[name + "_se"] = mx[name + "_se"].sel(bed_model=b).values if name + "_se" in mx else None
    row["length_ratio_trend_rho"] = rho(MX_TAU, row["ratio_saltation_length"])
    row["height_ratio_trend_rho"] = rho(MX_TAU, row["ratio_saltation_height"])
    row["iterations_max"] = float(np.nanmax(mx["coupling_iterations"].sel(bed_model=b).values))
    row["converged_runs"] = int(np.nansum(mx["coupling_converged"].sel(bed_model=b).values * mx.sizes["seed"]))
    mixed[b] = row

report = {
    "mixed_flow": {b: {k: _num(v) for k, v in row.items() if v is not None} for b, row in mixed.items()},
    "claims": claims,
    "thresholds": thr,
    "low_shields_regime": {b: {k: _num(v) for k, v in low[b].items()} for b in BEDS},
    "points_with_few_saltations": few,
    "relative_standard_error": {k: {b: _num(v) for b, v in q.items()} for k, q in quality.items()},
    "contacts_behind_pdfs": {k: _num(v) for k, v in contacts.items()},
    "shields": _num(TAU),
    "seeds": int(st.sizes["seed"]),
    "engine_source_hash": st.attrs.get("engine_source_hash"),
}
studylib.write_text(snakemake.output.json, json.dumps(report, indent=2) + "\n")


def fmt(v):
    if isinstance(v, list):
        return "[" + ", ".join(fmt(x) for x in v) + "]"
    if v is None:
        return "nan"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


lines = ["# Claims of the paper, evaluated", "",
         f"Every claim of MODEL.md §9, evaluated from the datasets of this run ({int(st.sizes['seed'])} seeds per point, "
         f"Shields numbers {', '.join(f'{t:g}' for t in TAU)}; engine {str(st.attrs.get('engine_source_hash'))[:12]}). "
         "Thresholds (config.yaml, analysis.claims): " + ", ".join(f"{k} = {v}" for k, v in thr.items()) + ".", "",
         "| # | Fig. | verdict | checks passed |", "|---|---|---|---|"]
for c in claims:
    lines.append(f"| {c['id']} | {c['figures']} | **{c['verdict']}** | {sum(k['passed'] for k in c['checks'])}/{len(c['checks'])} |")
for c in claims:
    lines += ["", f"## Claim {c['id']} (Fig. {c['figures']}): {c['verdict']}", "", f"> {c['statement']}", ""]
    for k in c["checks"]:
        lines.append(f"- {'PASS' if k['passed'] else 'FAIL'}: {k['check']}")
        for name, v in k["numbers"].items():
            lines.append(f"  - {name}: {fmt(v)}")
    if c.get("note"):
        lines += ["", c["note"]]
lines += ["", "## The low-Shields regime (MODEL.md §6)", "",
          "With the Table-2 coefficients and no lift or turbulence the model sustains little saltation at small Shields "
          "numbers: grains mostly rattle in pockets (micro-hops) and are deposited. Points with fewer than "
          f"{thr['min_saltations']} saltations over all seeds: " + (", ".join(f"{b} at {t:g}" for b, t in few) or "none") + ".", "",
          "| bed | tau* | saltations (all seeds) | micro-hop fraction | depositions per bed contact | converged runs |",
          "|---|---|---|---|---|---|"]
for b in BEDS:
    for i, t in enumerate(TAU):
        lines.append(f"| {b} | {t:g} | {int(low[b]['saltations'][i])} | {low[b]['micro_hop_fraction'][i]:.3f} | "
                     f"{low[b]['deposition_per_contact'][i]:.4f} | {int(low[b]['converged_runs'][i])}/{st.sizes['seed']} |")
lines += ["", "## Statistical quality of the plotted numbers", "",
          "Seed-to-seed standard error relative to the mean (Figs. 10 and 11):", "",
          "| tau* | " + " | ".join(f"L {b}" for b in BEDS) + " | " + " | ".join(f"H {b}" for b in BEDS) + " |",
          "|---" * (1 + 2 * len(BEDS)) + "|"]
for i, t in enumerate(TAU):
    lines.append(f"| {t:g} | " + " | ".join(f"{quality['saltation_length'][b][i]:.2%}" for b in BEDS) + " | "
                 + " | ".join(f"{quality['saltation_height'][b][i]:.2%}" for b in BEDS) + " |")
lines += ["", "## The mixed flow (MODEL.md §8, Fig. 12)", "",
          f"Two-way coupled runs ({mx.sizes['seed']} seed(s) per point): the grains' drag is a momentum sink of the flow, "
          "iterated to convergence with the grain count of the clear-water run. Ratios are mixed / clear water within "
          "each coupled run. u_mixed / u_clear is the fluid velocity ratio at 1 d and 2 d above the bed datum; "
          "tau_f,b / rho u*^2 is the fluid share of the bed shear (the rest is carried by the grains).", "",
          "| bed | tau* | tau_f,b / rho u*^2 | u_mixed / u_clear at 1 d | at 2 d | R_L (length) | R_H (height) |",
          "|---|---|---|---|---|---|---|"]
for b in BEDS:
    r = mixed[b]
    for i, t in enumerate(MX_TAU):
        lines.append(f"| {b} | {t:g} | {r['fluid_bed_shear_fraction'][i]:.3f} | {r['velocity_ratio_at_1d'][i]:.3f} | "
                     f"{r['velocity_ratio_at_2d'][i]:.3f} | {r['ratio_saltation_length'][i]:.3f} | {r['ratio_saltation_height'][i]:.3f} |")
lines += [""]
for b in BEDS:
    r = mixed[b]
    lines.append(f"- {b}: the grains carry {1 - np.nanmax(r['fluid_bed_shear_fraction']):.0%} to "
                 f"{1 - np.nanmin(r['fluid_bed_shear_fraction']):.0%} of the bed shear; the flow at 1 d is slowed to "
                 f"{np.nanmin(r['velocity_ratio_at_1d']):.0%}-{np.nanmax(r['velocity_ratio_at_1d']):.0%} of clear water; "
                 f"R_L spans {np.nanmin(r['ratio_saltation_length']):.2f}-{np.nanmax(r['ratio_saltation_length']):.2f} "
                 f"(Spearman rho against tau* {r['length_ratio_trend_rho']:+.2f}), R_H "
                 f"{np.nanmin(r['ratio_saltation_height']):.2f}-{np.nanmax(r['ratio_saltation_height']):.2f} "
                 f"(rho {r['height_ratio_trend_rho']:+.2f}); at most {r['iterations_max']:.0f} iterations, "
                 f"{r['converged_runs']} of {mx.sizes['seed'] * len(MX_TAU)} runs converged.")
lines += ["", "Contacts behind each PDF of Fig. 13 (all seeds):", "",
          "| tau* | " + " | ".join(contacts) + " |", "|---" * (1 + len(contacts)) + "|"]
for i, t in enumerate(TAU):
    lines.append(f"| {t:g} | " + " | ".join(str(int(v[i])) for v in contacts.values()) + " |")
studylib.write_text(snakemake.output.md, "\n".join(lines) + "\n")
print("\n".join(f"claim {c['id']}: {c['verdict']}" for c in claims))
