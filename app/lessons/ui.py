"""Every fixed string of the lesson pages and of the exercise feedback, in German and English.

The German follows the lecture's terms. ``t(key, lang, **params)`` fills ``{name}`` placeholders;
a missing key raises ``KeyError`` (the tests render every page in both languages, so none can slip).
"""

from __future__ import annotations

STRINGS: dict[str, dict[str, str]] = {
    # --- page chrome ---
    "page.lessons": {"de": "Lektionen", "en": "Lessons"},
    "page.lab": {"de": "Labor", "en": "Lab"},
    "page.home": {"de": "Startseite", "en": "Start page"},
    "page.lesson_n": {"de": "Lektion {n}", "en": "Lesson {n}"},
    "page.prev": {"de": "Zurück: {title}", "en": "Previous: {title}"},
    "page.next": {"de": "Weiter: {title}", "en": "Next: {title}"},
    "page.exercises": {"de": "Übungen", "en": "Exercises"},
    "page.exercises_hint": {
        "de": "Die Zahlen sind aus deinem Seed gewürfelt; geprüft wird auf dem Server. Dezimalkomma und "
        "-punkt gehen beide, ebenso Ausdrücke wie pi/6 oder sqrt(2)/2.",
        "en": "The numbers are drawn from your seed; answers are checked on the server. Decimal comma or "
        "point both work, as do expressions such as pi/6 or sqrt(2)/2.",
    },
    "page.seed": {"de": "Dein Seed", "en": "Your seed"},
    "page.seed_change": {"de": "Seed ändern", "en": "Change seed"},
    "page.seed_prompt": {
        "de": "Neuer Seed (z. B. deine Matrikelnummer; Buchstaben, Ziffern, - und _):",
        "en": "New seed (e.g. your student number; letters, digits, - and _):",
    },
    "page.seed_invalid": {"de": "Ungültiger Seed.", "en": "Invalid seed."},
    "page.progress": {"de": "Fortschritt", "en": "Progress"},
    "page.progress_n": {"de": "{done} von {total} gelöst", "en": "{done} of {total} solved"},
    "page.export": {"de": "Fortschritt exportieren", "en": "Export progress"},
    "page.import": {"de": "Fortschritt importieren", "en": "Import progress"},
    "page.import_ok": {
        "de": "Fortschritt importiert: {n} Einträge.",
        "en": "Progress imported: {n} entries.",
    },
    "page.import_bad": {
        "de": "Diese Datei ist kein RoboDyn-Fortschritt.",
        "en": "This file is not RoboDyn progress.",
    },
    "page.storage_off": {
        "de": "Der Browser speichert nichts (privater Modus?): exportiere deinen Fortschritt vor dem "
        "Schließen.",
        "en": "This browser does not store anything (private mode?): export your progress before closing.",
    },
    "page.lang": {"de": "Sprache", "en": "Language"},
    "page.open_lab": {"de": "Im Labor öffnen", "en": "Open in the lab"},
    "page.figure": {"de": "Abb. {n}", "en": "Fig. {n}"},
    "page.loading": {"de": "Lädt …", "en": "Loading…"},
    "page.load_3d": {"de": "3D-Ansicht laden", "en": "Load the 3D view"},
    "page.error": {"de": "Fehler: {detail}", "en": "Error: {detail}"},
    "page.offline": {"de": "Der Server antwortet nicht.", "en": "The server does not answer."},
    "page.index_title": {"de": "Lektionen zur Roboterdynamik", "en": "Lessons on robot dynamics"},
    "page.index_intro": {
        "de": "Neun Lektionen entlang der Vorlesung Robotermodellierung IV: vom Zweck des dynamischen "
        "Modells über Newton–Euler bis Lagrange, jede mit lebenden Abbildungen und Übungen.",
        "en": "Nine lessons along the lecture Robotermodellierung IV: from what the dynamic model is for, "
        "through Newton–Euler, to Lagrange, each with live figures and exercises.",
    },
    "page.module_pending": {
        "de": "Dieser Teil rechnet mit {module}; das Modul entsteht gerade und ist in dieser "
        "Installation noch nicht da.",
        "en": "This part computes with {module}; the module is being written and is not in this "
        "installation yet.",
    },
    "page.not_found": {"de": "Diese Lektion gibt es nicht.", "en": "There is no such lesson."},
    # --- boxes ---
    "box.note": {"de": "Hinweis", "en": "Note"},
    "box.warning": {"de": "Achtung", "en": "Caution"},
    "box.slide": {"de": "Zur Folie", "en": "About the slide"},
    "box.summary": {"de": "Zusammenfassung", "en": "Summary"},
    "box.details": {"de": "Herleitung", "en": "Derivation"},
    "box.example": {"de": "Beispiel", "en": "Example"},
    # --- exercise widgets ---
    "ex.kind.numeric": {"de": "Zahl", "en": "Number"},
    "ex.kind.vector": {"de": "Vektor", "en": "Vector"},
    "ex.kind.matrix": {"de": "Matrix", "en": "Matrix"},
    "ex.kind.choice": {"de": "Auswahl", "en": "Choice"},
    "ex.kind.ordering": {"de": "Reihenfolge", "en": "Order"},
    "ex.kind.multi": {"de": "Mehrere Größen", "en": "Several quantities"},
    "ex.kind.symbolic": {"de": "Formel", "en": "Formula"},
    "ex.sym.placeholder": {"de": "Formel eingeben, z. B. m2*a2^2/4", "en": "type a formula, e.g. m2*a2^2/4"},
    "ex.sym.preview": {"de": "So lese ich deine Eingabe:", "en": "How your input reads:"},
    "ex.sym.help_title": {"de": "Wie schreibe ich Formeln?", "en": "How do I type formulas?"},
    "ex.sym.help": {
        "de": "Rechenzeichen + − * / und ^ (oder **), Klammern; ein Leerzeichen oder nichts zwischen zwei "
        "Faktoren multipliziert (2 a1 m2, 2a1). Funktionen sin, cos, tan, sqrt: cos(θ1+θ2), cos θ2, "
        "sin^2 θ1. Die Kurzformen der Vorlesung c1, s2, c12 = cos(θ1+θ2), s12 gehen auch, ebenso pi. "
        "Dezimalpunkt oder -komma. Exponenten sind ganze oder halbe Zahlen bis 10. Erlaubte Namen "
        "(jeweils mit allen Schreibweisen):",
        "en": "Operators + − * / and ^ (or **), parentheses; a space or nothing between two factors "
        "multiplies (2 a1 m2, 2a1). Functions sin, cos, tan, sqrt: cos(θ1+θ2), cos θ2, sin^2 θ1. The "
        "lecture's shorthands c1, s2, c12 = cos(θ1+θ2), s12 work too, and pi. Decimal point or comma. "
        "Exponents are whole or half numbers up to 10. Allowed names (each with all its spellings):",
    },
    "ex.check": {"de": "Prüfen", "en": "Check"},
    "ex.give_up": {"de": "Lösung zeigen", "en": "Show solution"},
    "ex.give_up_confirm": {
        "de": "Lösung wirklich zeigen? Die Übung zählt dann nicht als gelöst.",
        "en": "Really show the solution? The exercise will then not count as solved.",
    },
    "ex.retry": {"de": "Neue Zahlen", "en": "New numbers"},
    "ex.unit": {"de": "Einheit", "en": "Unit"},
    "ex.up": {"de": "nach oben", "en": "move up"},
    "ex.down": {"de": "nach unten", "en": "move down"},
    "ex.hint_n": {"de": "Tipp {n}", "en": "Hint {n}"},
    "ex.solution": {"de": "Lösung", "en": "Solution"},
    "ex.reference": {"de": "Referenzwert", "en": "Reference value"},
    "ex.solved": {"de": "gelöst", "en": "solved"},
    "ex.revealed": {"de": "Lösung angesehen", "en": "solution seen"},
    "ex.attempts": {"de": "Versuche: {n}", "en": "Attempts: {n}"},
    "ex.open_stepper": {
        "de": "Im Newton–Euler-Schrittmodus öffnen (bei {step})",
        "en": "Open the Newton–Euler stepper (at {step})",
    },
    "ex.show_stepper": {"de": "Schrittmodus hier anzeigen", "en": "Show the stepper here"},
    "ex.multiple": {
        "de": "Mehrere Antworten können richtig sein.",
        "en": "More than one answer may be right.",
    },
    "ex.single": {"de": "Genau eine Antwort ist richtig.", "en": "Exactly one answer is right."},
    "ex.order_hint": {
        "de": "Bringe die Einträge mit ↑/↓ in die richtige Reihenfolge.",
        "en": "Put the entries in the right order with ↑/↓.",
    },
    "ex.tolerance": {"de": "Toleranz ±{pct} %", "en": "tolerance ±{pct} %"},
    "ex.exact": {"de": "exakt", "en": "exact"},
    # --- feedback ---
    "fb.correct": {"de": "Richtig!", "en": "Correct!"},
    "fb.wrong": {"de": "Noch nicht richtig.", "en": "Not right yet."},
    "fb.wrong_fields": {"de": "Noch nicht richtig: {fields}.", "en": "Not right yet: {fields}."},
    "fb.first_wrong": {
        "de": "Die erste abweichende Größe ist {step}.",
        "en": "The first quantity that differs is {step}.",
    },
    "fb.components": {"de": "Komponenten {which} weichen ab.", "en": "Components {which} differ."},
    "fb.entries": {"de": "{n} Einträge weichen ab.", "en": "{n} entries differ."},
    "fb.entries_one": {"de": "1 Eintrag weicht ab.", "en": "1 entry differs."},
    "fb.too_large": {"de": "Dein Wert ist zu groß.", "en": "Your value is too large."},
    "fb.too_small": {"de": "Dein Wert ist zu klein.", "en": "Your value is too small."},
    "fb.sign": {
        "de": "Der Betrag stimmt, das Vorzeichen nicht.",
        "en": "The magnitude is right, the sign is not.",
    },
    "fb.unit_mismatch": {
        "de": "Die Zahl passt zur Einheit {unit}, nicht zur gewählten {chosen}. Prüfe die Einheit.",
        "en": "The number fits the unit {unit}, not the chosen {chosen}. Check the unit.",
    },
    "fb.choice_wrong": {"de": "Die Auswahl stimmt noch nicht.", "en": "The selection is not right yet."},
    "fb.choice_partial": {
        "de": "Teilweise richtig: es fehlt etwas oder ist zu viel ausgewählt.",
        "en": "Partly right: something is missing or too much is selected.",
    },
    "fb.order_wrong": {
        "de": "Die Reihenfolge stimmt ab Position {pos} nicht.",
        "en": "The order is wrong from position {pos} on.",
    },
    "fb.solution_after": {
        "de": "Nach {n} weiteren Fehlversuchen wird die Lösung gezeigt.",
        "en": "The solution is shown after {n} more wrong attempts.",
    },
    "fb.solution_after_one": {
        "de": "Nach einem weiteren Fehlversuch wird die Lösung gezeigt.",
        "en": "The solution is shown after one more wrong attempt.",
    },
    "fb.sym.missing": {"de": "In \\({field}\\) fehlt {term}.", "en": "Your \\({field}\\) lacks {term}."},
    "fb.sym.extra": {
        "de": "In \\({field}\\) gehört {term} nicht hinein.",
        "en": "In \\({field}\\), {term} does not belong.",
    },
    "fb.sym.sign": {
        "de": "Bei {term_dat} in \\({field}\\) stimmt das Vorzeichen nicht.",
        "en": "The sign of {term_dat} in \\({field}\\) is wrong.",
    },
    "fb.sym.factor": {
        "de": "Bei {term_dat} in \\({field}\\) ist ein Faktor {factor} zu viel.",
        "en": "In \\({field}\\), {term_dat} has a factor {factor} too much.",
    },
    "fb.sym.coefficient": {
        "de": "Der Vorfaktor bei {term_dat} in \\({field}\\) stimmt nicht: prüfe Massen und Längen darin.",
        "en": "The coefficient of {term_dat} in \\({field}\\) is wrong: check the masses and lengths in it.",
    },
    "fb.sym.more": {"de": "Dazu {n} weitere Abweichungen.", "en": "And {n} more differences."},
    "fb.sym.more_one": {"de": "Dazu eine weitere Abweichung.", "en": "And one more difference."},
    "fb.sym.sign_all": {
        "de": "Bis auf das Vorzeichen richtig.",
        "en": "Right except for the sign.",
    },
    "fb.sym.not_equal": {
        "de": "Dein Ausdruck ist nicht gleich dem gesuchten (an Zufallspunkten geprüft).",
        "en": "Your expression is not equal to the one asked for (checked at random points).",
    },
    # --- typical mistakes ---
    "mis.no_gravity": {
        "de": "Ohne Gravitation gerechnet? Sie steckt in der Basisbeschleunigung ⁰v̇_0 = −⁰g.",
        "en": "Computed without gravity? It enters as the base acceleration ⁰v̇_0 = −⁰g.",
    },
    "mis.gravity_sign": {
        "de": "Vorzeichen der Gravitation: ⁰v̇_0 = −⁰g, die Basis wird mit 1 g nach oben beschleunigt.",
        "en": "Sign of gravity: ⁰v̇_0 = −⁰g, the base is accelerated upwards by 1 g.",
    },
    "mis.moment_last_term": {
        "de": "Im Momentenausgleich fehlt der letzte Term ⁱu_{i+1} × ⁱ_{i+1}R·ⁱ⁺¹f_{i+1} – auf der Folie "
        "ist er abgeschnitten.",
        "en": "The moment balance lacks its last term ⁱu_{i+1} × ⁱ_{i+1}R·ⁱ⁺¹f_{i+1} – the slide cuts it "
        "off.",
    },
    "mis.omegad_coupling": {
        "de": "Es fehlt der Term ⁱω_i × θ̇_{i+1}·ⁱe_zi in der Winkelbeschleunigung.",
        "en": "The term ⁱω_i × θ̇_{i+1}·ⁱe_zi of the angular acceleration is missing.",
    },
    "mis.coriolis_factor": {
        "de": "Der Coriolis-Term hat den Faktor 2: 2·(ᴬω_B × ᴬ_BR·ᴮv_q).",
        "en": "The Coriolis term has a factor 2: 2·(ᴬω_B × ᴬ_BR·ᴮv_q).",
    },
    "mis.coriolis_missing": {
        "de": "Der Punkt bewegt sich in B: der Coriolis-Term 2·(ᴬω_B × ᴬ_BR·ᴮv_q) fehlt.",
        "en": "The point moves in B: the Coriolis term 2·(ᴬω_B × ᴬ_BR·ᴮv_q) is missing.",
    },
    "mis.no_rotation": {
        "de": "Die Vektoren aus B müssen erst mit ᴬ_BR nach A gedreht werden.",
        "en": "Vectors given in B must first be rotated into A with ᴬ_BR.",
    },
    "mis.origin_missing": {
        "de": "Der Ursprung von B wird selbst beschleunigt: ᴬv̇_OB fehlt.",
        "en": "The origin of B accelerates too: ᴬv̇_OB is missing.",
    },
    "mis.product_sign": {
        "de": "Im Tensor stehen die Deviationsmomente mit Minuszeichen: −ᴬi_xy usw.",
        "en": "The tensor holds the products of inertia with a minus sign: −ᴬi_xy etc.",
    },
    "mis.center_vs_corner": {
        "de": "Das ist der Tensor um den Schwerpunkt; gefragt ist er um die Ecke A (oder umgekehrt).",
        "en": "That is the tensor about the centre of mass; the question asks about the corner A (or the "
        "other way round).",
    },
    "mis.outer_missing": {
        "de": "Es fehlt das dyadische Produkt ᴬu_C·ᴬu_Cᵀ (die Folie schreibt es fälschlich als ᴬu_Cᵀ·ᴬu_C).",
        "en": "The outer product ᴬu_C·ᴬu_Cᵀ is missing (the slide misprints it as ᴬu_Cᵀ·ᴬu_C).",
    },
    "mis.outer_sign": {
        "de": "Das dyadische Produkt wird abgezogen: m·(uᵀu·E₃ − u·uᵀ).",
        "en": "The outer product is subtracted: m·(uᵀu·E₃ − u·uᵀ).",
    },
    "mis.steiner_direction": {
        "de": "Vom Schwerpunkt weg wird der Steiner-Anteil addiert, nicht abgezogen.",
        "en": "Moving away from the centre of mass, the Steiner part is added, not subtracted.",
    },
    "mis.other_axis": {
        "de": "Das ist die andere Hauptachse (um 90° gedreht).",
        "en": "That is the other principal axis (turned by 90°).",
    },
    "mis.gyro_missing": {
        "de": "Es fehlt der Kreiselterm ω × ᶜI·ω.",
        "en": "The gyroscopic term ω × ᶜI·ω is missing.",
    },
    "mis.cross_order": {
        "de": "Reihenfolge im Kreuzprodukt: ω × (ᶜI·ω), nicht (ᶜI·ω) × ω.",
        "en": "Order of the cross product: ω × (ᶜI·ω), not (ᶜI·ω) × ω.",
    },
    "mis.u_next_missing": {
        "de": "Ortsvektoren: ⁱu_C{i+1} = ⁱu_{i+1} + ⁱ_{i+1}R·ⁱ⁺¹u_C{i+1} – der Vektor zum Ursprung i+1 "
        "fehlt.",
        "en": "Position vectors: ⁱu_C{i+1} = ⁱu_{i+1} + ⁱ_{i+1}R·ⁱ⁺¹u_C{i+1} – the vector to origin i+1 "
        "is missing.",
    },
    "mis.not_rotated": {
        "de": "Nur gedreht ist nicht genug: Ortsvektoren beziehen sich auf verschiedene Ursprünge.",
        "en": "Rotating is not enough: position vectors refer to different origins.",
    },
    "mis.half": {"de": "Faktor ½ vergessen?", "en": "Forgot the factor ½?"},
    "mis.add_mul": {
        "de": "Das ist die Zahl der anderen Operation (Additionen statt Multiplikationen oder umgekehrt).",
        "en": "That is the count of the other operation (additions instead of multiplications or vice "
        "versa).",
    },
    "mis.sym.middle": {
        "de": "Die Punktmassen sitzen in den Segmentmitten: ihr Abstand ist a_i/2, also (a_i/2)² = a_i²/4.",
        "en": "The point masses sit in the middle of the links: their distance is a_i/2, hence "
        "(a_i/2)² = a_i²/4.",
    },
    "mis.sym.mass_cos": {
        "de": "Der Term mit cos θ₂ fehlt: der Abstand der Masse 2 von Gelenk 1 hängt von θ₂ ab.",
        "en": "The cos θ₂ term is missing: the distance of mass 2 from joint 1 depends on θ₂.",
    },
    "mis.sym.coriolis_sign": {
        "de": "Das Vorzeichen des Coriolis-Terms (mit θ̇₁θ̇₂) ist falsch.",
        "en": "The sign of the Coriolis term (with θ̇₁θ̇₂) is wrong.",
    },
    "mis.sym.coriolis_factor": {
        "de": "Der Coriolis-Term θ̇₁θ̇₂ kommt in n = C(θ, θ̇)θ̇ zweimal vor (Γ₁₁₂ und Γ₁₂₁): sein Faktor ist "
        "doppelt so groß wie der des Zentrifugalterms θ̇₂².",
        "en": "The Coriolis term θ̇₁θ̇₂ appears twice in n = C(θ, θ̇)θ̇ (Γ₁₁₂ and Γ₁₂₁): its factor is twice "
        "that of the centrifugal term θ̇₂².",
    },
    "mis.sym.gravity_epot": {
        "de": "Das sieht nach e_pot aus: g(θ) = ∂e_pot/∂θ, und die Ableitung macht aus der Höhe sin den cos.",
        "en": "That looks like e_pot: g(θ) = ∂e_pot/∂θ, and differentiating the height's sin gives a cos.",
    },
    "mis.sym.gravity_m2": {
        "de": "Auch die Masse m₂ hängt an Gelenk 1, im Abstand a₁: m₂a₁g·cos θ₁ gehört zu g₁.",
        "en": "Mass m₂ hangs on joint 1 too, at distance a₁: m₂a₁g·cos θ₁ belongs to g₁.",
    },
    "mis.sym.tau_no_gravity": {
        "de": "Die Gravitation g(θ) fehlt (y₀ zeigt nach oben).",
        "en": "Gravity g(θ) is missing (y₀ points up).",
    },
    "mis.sym.tau_gravity_sign": {
        "de": "Vorzeichen der Gravitation: g(θ) = +∂e_pot/∂θ steht mit Plus in τ.",
        "en": "Sign of gravity: g(θ) = +∂e_pot/∂θ enters τ with a plus.",
    },
    "mis.sym.tau_no_coriolis": {
        "de": "Die Zentrifugal- und Coriolis-Terme n(θ, θ̇) fehlen.",
        "en": "The centrifugal and Coriolis terms n(θ, θ̇) are missing.",
    },
    "mis.sym.ddt_chain": {
        "de": "∂l/∂θ̇ hängt auch von θ₂ ab: d/dt differenziert M(θ₂) mit (Kettenregel, Σ ∂/∂θ_j·θ̇_j) — die "
        "Terme mit θ̇·θ̇·sin θ₂ fehlen.",
        "en": "∂l/∂θ̇ depends on θ₂ too: d/dt differentiates M(θ₂) as well (chain rule, Σ ∂/∂θ_j·θ̇_j) — the "
        "terms with θ̇·θ̇·sin θ₂ are missing.",
    },
    "mis.sym.ddt_missing": {
        "de": "Das ist ∂l/∂θ̇ selbst; gefragt ist seine Zeitableitung d/dt.",
        "en": "That is ∂l/∂θ̇ itself; the question asks for its time derivative d/dt.",
    },
    "mis.sym.centre_origin": {
        "de": "Das ist die Beschleunigung im Ursprung 1; das Massenzentrum liegt a₁/2 zurück "
        "(¹u_C1 = −a₁/2·e_x).",
        "en": "That is the acceleration at origin 1; the centre of mass lies a₁/2 back (¹u_C1 = −a₁/2·e_x).",
    },
    "mis.direct_forgot_ng": {
        "de": "Erst n + g abziehen: θ̈ = M⁻¹(τ − n − g), nicht M⁻¹τ.",
        "en": "Subtract n + g first: θ̈ = M⁻¹(τ − n − g), not M⁻¹τ.",
    },
    "mis.direct_diagonal": {
        "de": "M ist nicht diagonal: die Gelenke sind über M₁₂ gekoppelt, löse das 2×2-System (oder M⁻¹).",
        "en": "M is not diagonal: the joints are coupled through M₁₂, solve the 2×2 system (or use M⁻¹).",
    },
    "mis.euler_dt": {
        "de": "Der Euler-Schritt multipliziert θ̈ mit Δt: θ̇(t+Δt) = θ̇ + θ̈·Δt.",
        "en": "The Euler step multiplies θ̈ by Δt: θ̇(t+Δt) = θ̇ + θ̈·Δt.",
    },
    "mis.euler_start": {
        "de": "Der Schritt beginnt bei der alten Geschwindigkeit: θ̇(t+Δt) = θ̇(t) + θ̈·Δt.",
        "en": "The step starts from the old velocity: θ̇(t+Δt) = θ̇(t) + θ̈·Δt.",
    },
    "mis.prismatic_moment": {
        "de": "Das ist die z-Komponente des Moments; ein Schubgelenk trägt die Kraft: τ = ⁱf_iᵀ·ⁱe_zi.",
        "en": "That is the z component of the moment; a prismatic joint carries the force: τ = ⁱf_iᵀ·ⁱe_zi.",
    },
    "mis.prismatic_norm": {
        "de": "Nur die Komponente längs der Schubachse zählt (Skalarprodukt mit ⁱe_zi), nicht der Betrag.",
        "en": "Only the component along the sliding axis counts (dot product with ⁱe_zi), not the magnitude.",
    },
    # --- answer errors ---
    "answer.empty": {"de": "Bitte einen Wert eingeben.", "en": "Please enter a value."},
    "answer.not_a_number": {"de": "„{text}“ ist keine Zahl.", "en": "“{text}” is not a number."},
    "answer.wrong_family": {
        "de": "Die Einheit „{unit}“ passt nicht; erlaubt: {allowed}.",
        "en": "The unit “{unit}” does not fit; allowed: {allowed}.",
    },
    "answer.shape": {"de": "Erwartet werden {n} Werte.", "en": "{n} values are expected."},
    "answer.missing": {"de": "Es fehlt die Angabe für {field}.", "en": "The value for {field} is missing."},
    "answer.bad": {
        "de": "Die Antwort hat nicht die erwartete Form.",
        "en": "The answer does not have the expected form.",
    },
    "answer.choice": {"de": "Bitte eine Antwort auswählen.", "en": "Please select an answer."},
    # --- formulas that cannot be read (the parser of app.lessons.symbolic) ---
    "sym.char": {
        "de": "Das Zeichen „{char}“ (Stelle {pos}) gehört nicht zur Formelschreibweise.",
        "en": "The character “{char}” (position {pos}) is not part of the formula syntax.",
    },
    "sym.unexpected": {
        "de": "„{token}“ an Stelle {pos} passt hier nicht hin.",
        "en": "“{token}” at position {pos} does not fit there.",
    },
    "sym.end": {"de": "Die Formel endet zu früh.", "en": "The formula ends too early."},
    "sym.missing_paren": {
        "de": "Es fehlt eine schließende Klammer.",
        "en": "A closing parenthesis is missing.",
    },
    "sym.extra_paren": {
        "de": "Eine schließende Klammer zu viel (Stelle {pos}).",
        "en": "One closing parenthesis too many (position {pos}).",
    },
    "sym.unknown_name": {
        "de": "Den Namen „{name}“ kenne ich nicht. Erlaubt: {allowed}, sin, cos, tan, sqrt, pi.",
        "en": "Unknown name “{name}”. Allowed: {allowed}, sin, cos, tan, sqrt, pi.",
    },
    "sym.func_arg": {
        "de": "Nach {func} fehlt das Argument, z. B. {func}(θ1+θ2).",
        "en": "{func} needs an argument, e.g. {func}(θ1+θ2).",
    },
    "sym.exponent": {
        "de": "Exponenten müssen ganze oder halbe Zahlen mit Betrag ≤ {n} sein.",
        "en": "Exponents must be whole or half numbers of size ≤ {n}.",
    },
    "sym.number_big": {"de": "Diese Zahl ist zu groß.", "en": "This number is too large."},
    "sym.division_by_zero": {"de": "Division durch null.", "en": "Division by zero."},
    "sym.too_long": {
        "de": "Die Formel ist zu lang (höchstens {n} Zeichen).",
        "en": "The formula is too long (at most {n} characters).",
    },
    "sym.too_deep": {
        "de": "Die Formel ist zu tief verschachtelt (höchstens {n} Ebenen).",
        "en": "The formula is nested too deeply (at most {n} levels).",
    },
    "sym.too_big": {
        "de": "Ausmultipliziert hätte die Formel mehr als {n} Terme: fasse sie zuerst zusammen.",
        "en": "Expanded, the formula would have more than {n} terms: simplify it first.",
    },
}


def t(key: str, lang: str, **params) -> str:
    """The string ``key`` in ``lang`` with ``{param}`` filled in; ``n = 1`` takes the singular form
    ``key_one`` where there is one ("1 Eintrag weicht ab", not "1 Einträge weichen ab").

    >>> t("fb.entries", "de", n=1), t("fb.entries", "en", n=3)
    ('1 Eintrag weicht ab.', '3 entries differ.')
    """
    if params.get("n") == 1 and f"{key}_one" in STRINGS:
        key = f"{key}_one"
    s = STRINGS[key][lang]
    for k, v in params.items():
        s = s.replace("{" + k + "}", str(v))
    return s


def bundle(lang: str, prefixes: tuple[str, ...] = ("ex.", "fb.", "page.", "answer.")) -> dict[str, str]:
    """The strings a page's script needs, in one language."""
    return {k: v[lang] for k, v in STRINGS.items() if k.startswith(prefixes)}
