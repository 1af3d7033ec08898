//! Densities of engineering materials, in kg/m³.
//!
//! Nominal room-temperature values from the sources listed per entry (the same table,
//! with the sources, is in docs/simulator-geometry.md). Real parts vary by a few percent
//! with alloy and process; an objects file can override any entry or add its own.

/// One material of the built-in table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub name: &'static str,
    /// kg/m³
    pub density: f64,
    pub source: &'static str,
}

/// The built-in materials, by name (lower case, `_` between words).
pub const MATERIALS: &[Material] = &[
    Material {
        name: "steel",
        density: 7850.0,
        source: "EN 1993-1-1 (Eurocode 3) §3.2.6, structural steel",
    },
    Material {
        name: "stainless_steel",
        density: 8000.0,
        source: "AISI 304 / EN 1.4301, EN 10088-1 Annex A",
    },
    Material {
        name: "cast_iron",
        density: 7200.0,
        source: "grey cast iron EN-GJL-250, EN 1561 (typical 7.2 g/cm³)",
    },
    Material {
        name: "ductile_iron",
        density: 7100.0,
        source: "spheroidal graphite iron EN-GJS-400, EN 1563 (typical 7.1 g/cm³)",
    },
    Material {
        name: "aluminium",
        density: 2700.0,
        source: "pure aluminium and alloy 6061-T6, ASM Handbook Vol. 2",
    },
    Material {
        name: "aluminium_7075",
        density: 2810.0,
        source: "alloy 7075-T6, ASM Handbook Vol. 2",
    },
    Material {
        name: "titanium",
        density: 4430.0,
        source: "Ti-6Al-4V (grade 5), ASTM B348 / ASM Handbook Vol. 2",
    },
    Material {
        name: "brass",
        density: 8530.0,
        source: "cartridge brass C26000, ASM Handbook Vol. 2",
    },
    Material {
        name: "copper",
        density: 8960.0,
        source: "pure copper C11000, ASM Handbook Vol. 2",
    },
    Material {
        name: "abs",
        density: 1040.0,
        source: "ABS, general purpose moulding grade (ISO 1183, typical 1.04 g/cm³)",
    },
    Material {
        name: "pla",
        density: 1240.0,
        source: "polylactide (ISO 1183, typical 1.24 g/cm³)",
    },
    Material {
        name: "nylon",
        density: 1140.0,
        source: "polyamide PA6 (ISO 1183, typical 1.14 g/cm³)",
    },
    Material {
        name: "pom",
        density: 1410.0,
        source: "polyoxymethylene homopolymer (ISO 1183, typical 1.41 g/cm³)",
    },
    Material {
        name: "peek",
        density: 1320.0,
        source: "unfilled PEEK (ISO 1183, typical 1.32 g/cm³)",
    },
    Material {
        name: "cfrp",
        density: 1600.0,
        source: "carbon-fibre/epoxy laminate, 60 % fibre volume (typical 1.55–1.6 g/cm³)",
    },
    Material {
        name: "water",
        density: 998.0,
        source: "water at 20 °C (CRC Handbook of Chemistry and Physics)",
    },
];

/// The built-in material called `name`.
pub fn lookup(name: &str) -> Option<&'static Material> {
    MATERIALS.iter().find(|m| m.name == name)
}

/// The candidate closest to `name` by edit distance, when it is close enough to be a typo.
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .into_iter()
        .map(|c| (edit_distance(name, c), c))
        .filter(|(d, c)| *d <= (c.len().max(name.len()) / 3).max(1))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_densities_positive() {
        for (i, m) in MATERIALS.iter().enumerate() {
            assert!(m.density > 0.0);
            assert!(MATERIALS[i + 1..].iter().all(|o| o.name != m.name));
        }
        assert_eq!(lookup("steel").map(|m| m.density), Some(7850.0));
    }

    #[test]
    fn typos_find_the_material() {
        let names = MATERIALS.iter().map(|m| m.name);
        assert_eq!(closest("aluminum", names.clone()), Some("aluminium"));
        assert_eq!(closest("stel", names.clone()), Some("steel"));
        assert_eq!(closest("unobtainium", names), None);
    }
}
