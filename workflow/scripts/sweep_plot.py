"""Figs. 9-11 share the sweep layout: a quantity against the Shields number, one series per bed."""
import numpy as np

import studylib


def errorbar_series(ax, ds, name, scale, bed, filled=True, label=None, offset=0.0, flow="clear_water"):
    style = studylib.BED_STYLE[bed]
    x = ds["shields"].values * (1 + offset)
    y = ds[name].sel(flow=flow, bed_model=bed).values * scale
    e = ds[name + "_se"].sel(flow=flow, bed_model=bed).values * scale
    ax.errorbar(x, y, yerr=np.nan_to_num(e), marker=style["marker"], color=style["color"], ms=4.5, lw=1, capsize=2,
                mfc=style["color"] if filled else "white", label=label)
