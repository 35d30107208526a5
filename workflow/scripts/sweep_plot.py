"""Figs. 9-12 share the sweep layout: a quantity against the Shields number, one series per bed."""
import numpy as np

import studylib


def errorbar_series(ax, ds, name, scale, bed, filled=True, label=None, offset=0.0, flow="clear_water", ls="-"):
    """`name` and `name_se` of one bed against the Shields number; `flow=None` for datasets
    without a flow dimension."""
    style = studylib.BED_STYLE[bed]
    where = dict(bed_model=bed) if flow is None else dict(flow=flow, bed_model=bed)
    x = ds["shields"].values * (1 + offset)
    y = ds[name].sel(**where).values * scale
    e = ds[name + "_se"].sel(**where).values * scale
    ax.errorbar(x, y, yerr=np.nan_to_num(e), marker=style["marker"], color=style["color"], ms=4.5, lw=1, capsize=2,
                mfc=style["color"] if filled else "white", ls=ls, label=label)
