"""What the stepper says beside an equation, in German and English: the slides' slips and the
simplifications for one joint type. Keys are equation-record ids (``pass.quantity``, quantity keys of
:mod:`app.notation`) and (quantity, joint type).

>>> sorted(SLIDE_NOTES), sorted(SIMPLIFICATIONS)
(['backward.n', 'forward.vd'], [('omegad', 'prismatic'), ('vd', 'revolute')])
>>> set(ARMATURE_NOTE) == {"de", "en"}
True
"""

from __future__ import annotations

#: Where a slide is misleading or incomplete (record id → {de, en}).
SLIDE_NOTES: dict[str, dict[str, str]] = {
    "backward.n": {
        "de": "Auf der Folie „Momentenausgleich“ fehlt am Ende der Faktor ⁱ⁺¹f_{i+1}: "
        "der letzte Term ist ⁱu_{i+1} × ⁱ_{i+1}R · ⁱ⁺¹f_{i+1}.",
        "en": "The slide \u201cMomentenausgleich\u201d stops before the last factor: the last term is "
        "ⁱu_{i+1} × ⁱ_{i+1}R · ⁱ⁺¹f_{i+1}.",
    },
    "forward.vd": {
        "de": "Die Folie schreibt ⁱω_{i+1}, ⁱω̇_{i+1}: das sind Winkelgeschwindigkeit und -beschleunigung "
        "von Segment i+1, ausgedrückt in {i}.",
        "en": "The slide writes ⁱω_{i+1}, ⁱω̇_{i+1}: the angular velocity and acceleration of link i+1, "
        "expressed in frame {i}.",
    },
}

#: The lecture's general equation simplified for one joint type ((quantity, joint) → {latex, de, en}).
SIMPLIFICATIONS: dict[tuple[str, str], dict[str, str]] = {
    ("omegad", "prismatic"): {
        "latex": r"{}^{i+1}\dot{\vec\omega}_{i+1} = {}^{i+1}_{i}R\,{}^{i}\dot{\vec\omega}_{i}",
        "de": "Vereinfachung für ein Schubgelenk: die Drehung wird nur umgerechnet.",
        "en": "Simplification for a prismatic joint: the rotation is only re-expressed.",
    },
    ("vd", "revolute"): {
        "latex": r"\ddot d_{i+1}\,{}^{i}\vec e_{z_i} = 2\,{}^{i}\vec\omega_{i+1}\times\dot d_{i+1}"
        r"\,{}^{i}\vec e_{z_i} = \vec 0",
        "de": "Vereinfachung für ein Rotationsgelenk: die Terme mit ḋ und d̈ entfallen.",
        "en": "Simplification for a revolute joint: the terms with ḋ and d̈ vanish.",
    },
}

#: Appended to the records when the robot's motor model adds the reflected rotor inertia to τ.
ARMATURE_NOTE: dict[str, str] = {
    "de": "Zusätzlich enthält τ die reflektierte Motorträgheit I_a·θ̈ (Motormodell an).",
    "en": "τ also contains the reflected rotor inertia I_a·θ̈ (motor model on).",
}
