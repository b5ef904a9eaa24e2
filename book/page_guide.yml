# What each chapter teaches, in one sentence: the "you will learn" line of the box that opens
# the page (book/_ext/page_guide.py adds it, with the answer's place and a link to the next
# page).  No results here: the answers are computed on the pages themselves.
notebooks/01_model: how the air a canopy drags along enters the mass matrix, and how Kirchhoff's equations follow from it in sympy.
notebooks/02_equilibrium: how the apparent-inertia couple tilts the steady glide, and how its equations are solved and checked.
notebooks/03_longitudinal: when the glide is stable in pitch, and how the minimum normal-force slope depends on density and apparent inertia.
notebooks/04_lateral: why a canopy with A₃₃ > A₁₁ cones, and where the paper's lateral rule is incomplete.
notebooks/05_large_disturbances: what the nonlinear equations do after large pitch and roll disturbances, and what the paper's figures show of it.
notebooks/06_eaton_comparison: what the paper's validation against Eaton's simulator needs that it does not print, and what a stand-in shows instead.
notebooks/07_ringsail_inertia: how an ellipsoid in potential flow estimates a ringsail's apparent inertia (Kidane's method).
notebooks/08_mars_descent: how an MSL-class ringsail descends on Mars with and without apparent inertia.
notebooks/09_ensembles: how the uncertain apparent inertia spreads the Mars descent over thousands of seeded runs.
notebooks/10_atlas: where in the plane of two parameters the glide is stable, cones or has no equilibrium.
notebooks/11_sensitivity: which of the inputs the paper does not print move its results, by Sobol' indices.
notebooks/12_two_body: whether a payload swinging on its riser changes the rigid body's answers.
notebooks/13_identify: whether a drop test can measure the apparent inertia, and how well.
notebooks/14_real_descent: what a real rocket's flight log measures of its parachute, and what it cannot.
notebooks/15_opening: how hard a parachute opens when its drag area and apparent mass grow, and how the model is validated.
