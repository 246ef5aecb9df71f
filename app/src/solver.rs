//! Linear solver set-up: presets, and the options flow
//! built-in defaults < case.toml `[solver.petsc]` < command line (DESIGN.md s.6).

use petsc::options;

/// PETSc options of a preset, without the leading dash.
pub fn preset_options(preset: &str) -> &'static [(&'static str, &'static str)] {
    match preset {
        // MUMPS LU: small problems and tests.
        "direct" => &[
            ("ksp_type", "preonly"),
            ("pc_type", "lu"),
            ("pc_factor_mat_solver_type", "mumps"),
        ],
        // CG + smoothed-aggregation GAMG; the rigid-body near-null space is attached to the matrix.
        // The relative tolerance applies to the true (unpreconditioned) residual.
        _ => &[
            ("ksp_type", "cg"),
            ("pc_type", "gamg"),
            ("ksp_norm_type", "unpreconditioned"),
            ("ksp_rtol", "1e-8"),
            ("ksp_max_it", "1000"),
        ],
    }
}

/// Puts the preset and the case's `[solver.petsc]` options (names with the leading dash) into
/// PETSc's database, except those given on the command line (already in the database from
/// PetscInitialize), which win.
pub fn apply_options(preset: &str, case_options: &[(String, Option<String>)]) -> petsc::Result<()> {
    let mut merged: Vec<(String, Option<String>)> = preset_options(preset)
        .iter()
        .map(|(k, v)| (format!("-{k}"), Some(v.to_string())))
        .collect();
    for (k, v) in case_options {
        match merged.iter_mut().find(|(mk, _)| mk == k) {
            Some(entry) => entry.1 = v.clone(),
            None => merged.push((k.clone(), v.clone())),
        }
    }
    for (name, value) in merged {
        if !options::has_name(&name)? {
            options::set_value(&name, value.as_deref())?;
        }
    }
    Ok(())
}
