"""Colours as people with a colour-vision deficiency see them, and how far apart two colours are.

* sRGB hex -> linear RGB -> CIE XYZ (D65) -> CIELAB (IEC 61966-2-1; CIE 15:2004).
* :func:`simulate`: dichromacy (protanopia, deuteranopia, tritanopia) by the matrices of
  G. M. Machado, M. M. Oliveira and L. A. F. Fernandes, "A Physiologically-based Model for
  Simulation of Color Vision Deficiency", IEEE Transactions on Visualization and Computer
  Graphics 15(6), 1291-1298 (2009), Table 1 at severity 1.0, applied to linear RGB.
* :func:`delta_e_2000`: the CIEDE2000 colour difference (CIE 142-2001), as written out by
  G. Sharma, W. Wu and E. N. Dalal, "The CIEDE2000 Color-Difference Formula: Implementation
  Notes, Supplementary Test Data, and Mathematical Observations", Color Research and
  Application 30(1), 21-30 (2005); tests/test_colour_vision.py checks it on their test pairs.
* :func:`contrast_ratio`: WCAG 2's contrast ratio of two colours.
"""

from __future__ import annotations

import math

import numpy as np

#: Machado, Oliveira & Fernandes (2009), severity 1.0: linear RGB in, linear RGB out.
MACHADO_2009 = {
    "protanopia": np.array([[0.152286, 1.052583, -0.204868],
                            [0.114503, 0.786281, 0.099216],
                            [-0.003882, -0.048116, 1.051998]]),
    "deuteranopia": np.array([[0.367322, 0.860646, -0.227968],
                              [0.280085, 0.672501, 0.047413],
                              [-0.011820, 0.042940, 0.968881]]),
    "tritanopia": np.array([[1.255528, -0.076749, -0.178779],
                            [-0.078411, 0.930809, 0.147602],
                            [0.004733, 0.691367, 0.303900]]),
}
VISIONS = ("normal", *MACHADO_2009)

#: linear sRGB -> XYZ (D65), and the D65 white point.
SRGB_TO_XYZ = np.array([[0.4124564, 0.3575761, 0.1804375],
                        [0.2126729, 0.7151522, 0.0721750],
                        [0.0193339, 0.1191920, 0.9503041]])
WHITE_D65 = np.array([0.95047, 1.0, 1.08883])


def linear_rgb(colour: str) -> np.ndarray:
    """``"#rrggbb"`` as linear RGB in [0, 1]."""
    text = colour.lstrip("#")
    if len(text) != 6:
        raise ValueError(f"colour must be '#rrggbb'; got {colour!r}")
    c = np.array([int(text[i:i + 2], 16) / 255.0 for i in (0, 2, 4)])
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def simulate(rgb: np.ndarray, vision: str) -> np.ndarray:
    """Linear RGB ``rgb`` as seen with ``vision`` (one of :data:`VISIONS`), clipped to [0, 1]."""
    if vision == "normal":
        return rgb
    return np.clip(MACHADO_2009[vision] @ rgb, 0.0, 1.0)


def lab(rgb: np.ndarray) -> np.ndarray:
    """CIELAB (D65) of linear RGB ``rgb``."""
    t = SRGB_TO_XYZ @ rgb / WHITE_D65
    d = 6.0 / 29.0
    f = np.where(t > d ** 3, np.cbrt(t), t / (3 * d * d) + 4.0 / 29.0)
    return np.array([116.0 * f[1] - 16.0, 500.0 * (f[0] - f[1]), 200.0 * (f[1] - f[2])])


def delta_e_2000(lab1, lab2) -> float:
    """CIEDE2000 difference of two CIELAB colours (kL = kC = kH = 1)."""
    L1, a1, b1 = (float(v) for v in lab1)
    L2, a2, b2 = (float(v) for v in lab2)
    c_mean = (math.hypot(a1, b1) + math.hypot(a2, b2)) / 2
    g = 0.5 * (1 - math.sqrt(c_mean ** 7 / (c_mean ** 7 + 25.0 ** 7)))
    a1p, a2p = (1 + g) * a1, (1 + g) * a2
    c1p, c2p = math.hypot(a1p, b1), math.hypot(a2p, b2)
    h1p = math.degrees(math.atan2(b1, a1p)) % 360 if c1p else 0.0
    h2p = math.degrees(math.atan2(b2, a2p)) % 360 if c2p else 0.0
    dl, dc = L2 - L1, c2p - c1p
    if c1p * c2p == 0:
        dh = 0.0
    else:
        dh = h2p - h1p
        dh = dh - 360 if dh > 180 else dh + 360 if dh < -180 else dh
    dH = 2 * math.sqrt(c1p * c2p) * math.sin(math.radians(dh / 2))
    l_mean, cp_mean = (L1 + L2) / 2, (c1p + c2p) / 2
    if c1p * c2p == 0:
        h_mean = h1p + h2p
    elif abs(h1p - h2p) <= 180:
        h_mean = (h1p + h2p) / 2
    else:
        h_mean = (h1p + h2p + 360) / 2 if h1p + h2p < 360 else (h1p + h2p - 360) / 2
    t = (1 - 0.17 * math.cos(math.radians(h_mean - 30)) + 0.24 * math.cos(math.radians(2 * h_mean))
         + 0.32 * math.cos(math.radians(3 * h_mean + 6))
         - 0.20 * math.cos(math.radians(4 * h_mean - 63)))
    d_theta = 30 * math.exp(-(((h_mean - 275) / 25) ** 2))
    r_c = 2 * math.sqrt(cp_mean ** 7 / (cp_mean ** 7 + 25.0 ** 7))
    s_l = 1 + 0.015 * (l_mean - 50) ** 2 / math.sqrt(20 + (l_mean - 50) ** 2)
    s_c = 1 + 0.045 * cp_mean
    s_h = 1 + 0.015 * cp_mean * t
    r_t = -math.sin(math.radians(2 * d_theta)) * r_c
    return math.sqrt((dl / s_l) ** 2 + (dc / s_c) ** 2 + (dH / s_h) ** 2
                     + r_t * (dc / s_c) * (dH / s_h))


def distance(colour1: str, colour2: str, vision: str = "normal") -> float:
    """CIEDE2000 difference of two ``"#rrggbb"`` colours as seen with ``vision``."""
    return delta_e_2000(lab(simulate(linear_rgb(colour1), vision)),
                        lab(simulate(linear_rgb(colour2), vision)))


def contrast_ratio(colour1: str, colour2: str = "#ffffff") -> float:
    """WCAG 2's contrast ratio (1 to 21) of two ``"#rrggbb"`` colours."""
    y1, y2 = (float(SRGB_TO_XYZ[1] @ linear_rgb(c)) for c in (colour1, colour2))
    return (max(y1, y2) + 0.05) / (min(y1, y2) + 0.05)
