"""Programming exercise: Steiner's theorem (parallel axes) in matrix form ("Satz von Steiner").

Frame C sits in the centre of mass with axes parallel to frame A; ᴬu_C is the vector from the origin of
A to C, expressed in A (m). Implement

* ``steiner(I_c, m, u_c)`` → ᴬI (3×3 numpy array, kg·m²) from ᶜI (3×3, kg·m²), the mass m (kg) and ᴬu_C.

The slide prints the matrix form with ᴬu_Cᵀ·ᴬu_C twice; one of the two is the outer product
ᴬu_C·ᴬu_Cᵀ (a 3×3 matrix). Which one — and why must it be?

Check:  python -m app check steiner exercises/steiner.py
"""

import numpy as np


def steiner(I_c: np.ndarray, m: float, u_c: np.ndarray) -> np.ndarray:
    """ᴬI = ᶜI + (your Steiner term) (kg·m²)."""
    raise NotImplementedError("apply Steiner's theorem")
