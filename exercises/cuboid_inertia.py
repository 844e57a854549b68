"""Programming exercise: the inertia tensor of the lecture's cuboid ("Massenverteilung: Beispiel Quader").

A homogeneous cuboid of mass m (kg) with edges w along x_A, l along y_A and h along z_A (m) has one
corner at the origin of frame A. Implement

* ``cuboid_inertia_corner(m, w, l, h)`` → ᴬI, the tensor about the corner A (axes of A), and
* ``cuboid_inertia_center(m, w, l, h)`` → ᶜI, the tensor about the centre of mass C (axes parallel to A),

both as 3×3 numpy arrays in kg·m². Remember the lecture's layout of the tensor:

          ⎡  ᴬi_xx  −ᴬi_xy  −ᴬi_xz ⎤
    ᴬI =  ⎢ −ᴬi_xy   ᴬi_yy  −ᴬi_yz ⎥        ᴬi_xx = ∭ (y² + z²) dm,   ᴬi_xy = ∭ x y dm, …
          ⎣ −ᴬi_xz  −ᴬi_yz   ᴬi_zz ⎦

Check:  python -m app check cuboid exercises/cuboid_inertia.py
"""

import numpy as np


def cuboid_inertia_corner(m: float, w: float, l: float, h: float) -> np.ndarray:
    """ᴬI about the corner A (kg·m²)."""
    raise NotImplementedError("compute the tensor about the corner")


def cuboid_inertia_center(m: float, w: float, l: float, h: float) -> np.ndarray:
    """ᶜI about the centre of mass C, axes parallel to the edges (kg·m²)."""
    raise NotImplementedError("compute the tensor about the centre of mass")
