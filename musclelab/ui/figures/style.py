"""The look of the figures: colours, sizes, margins (numbers and strings only)."""

from __future__ import annotations

# The palette: colours that the common colour-vision deficiencies (protanopia, deuteranopia,
# tritanopia) still tell apart wherever a figure shows them together, each at 3:1 or more
# against white (WCAG 1.4.11); tests/test_colour_vision.py checks both. Okabe & Ito's blue,
# bluish green and reddish purple, their orange darkened to reach 3:1, a crimson red.
BLUE, ORANGE, GREEN, RED = "#0072B2", "#B86E00", "#009E73", "#C0002B"
BLACK, GREY, LIGHT_GREY, DARK = "#111111", "#767676", "#c8c8c8", "#333333"
PURPLE = "#CC79A7"
#: The student's prediction (Predict first): a cross and dashed lines, named, not colour alone.
PREDICTION = "#ad1457"
#: One colour per formulation, the same in every figure of the rigid-versus-elastic lab
#: (the palette's blue, orange and reddish purple).
FORMULATION_COLOURS = {"evolution": BLUE, "elastic_hill": ORANGE, "rigid_hill": PURPLE}
#: And one marker shape each, set along its lines and in its legend swatch, so that no
#: figure tells the formulations apart by colour alone (WCAG 1.4.1): a circle, a square, a
#: triangle (text glyphs, all in one Label mark per figure).
FORMULATION_MARKERS = {"evolution": "●", "elastic_hill": "■", "rigid_hill": "▲"}
#: The markers' font size [px] and how many each line carries, spread along it.
TAG_SIZE, TAGS_PER_LINE = 13, 5
EVENT_COLOURS = {"tendon_taut": RED, "tendon_slack": "#5E3C99",
                 "speed_limit_reached": PURPLE, "domain_reached": BLACK}
MARGIN = {"top": 40, "bottom": 56, "left": 64, "right": 24}
#: Fraction of the data's span left empty above it in the time and speed plots (the event
#: labels, and bqplot's legend in an export).
LEGEND_ROOM = 0.55
#: Where the legend-only lines lie: far outside every axis range (which the figures set).
OFF_PLOT = -1e12
#: Equilibrium markers: size, outline width, and (colour, filled, legend text) of each style.
EQ_SIZE, EQ_STROKE = 110, 2.5
#: Sizes relative to EQ_SIZE: the state point, the points where v reaches -vmax, the dots that
#: mark the state on the time and speed plots, the event pins.
STATE_SIZE, LIMIT_SIZE, TIME_DOT_SIZE, PIN_SIZE = 0.6, 0.45, 0.3, 0.08
EQUILIBRIUM_STYLES = ((GREEN, True, "equilibrium, stable (filled)"),
                      (GREEN, False, "equilibrium, unstable (hollow)"),
                      (GREY, True, "outside [LM_min, LM_max] (grey)"))
#: The legend box of an exported figure: bqplot sizes it as (longest label + 2) em of the
#: box's own font size, so 7px makes it fit 11.5px text (it would be twice too wide otherwise).
LEGEND_STYLE = {"fill": "white", "fill-opacity": 0.85, "stroke": LIGHT_GREY, "font-size": "7px"}
LEGEND_TEXT = {"font-size": "11.5px"}
TITLE_STYLE = {"font-size": "14px"}
#: The outcome map's categories (musclelab/ui/outcome_grid.py: CATEGORIES, in order): settles
#: at A, B, C, another equilibrium; still moving; stops early; refused (the neutral grey).
OUTCOME_COLOURS = {"A": BLUE, "B": ORANGE, "C": GREEN, "other": PURPLE, "moving": RED,
                   "stopped": BLACK, "refused": GREY}
#: The outcome map's sequential scale (viridis, low to high) and the colour of a cell without
#: a value (never reached, did not settle, refused): a light grey, apart from every step of
#: the scale with every kind of vision (tests/test_colour_vision.py).
SEQUENTIAL = ("#440154", "#472d7b", "#3b528b", "#2c728e", "#21918c", "#28ae80", "#5ec962",
              "#addc30", "#fde725")
MISSING = LIGHT_GREY
