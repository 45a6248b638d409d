//! Materials and Coulomb friction per material pair.

/// Material names and the symmetric table of friction coefficients μ.
#[derive(Clone, Debug, Default)]
pub struct Materials {
    names: Vec<String>,
    /// μ per pair, row-major over `names`; NaN where no coefficient was given.
    friction: Vec<f64>,
}

impl Materials {
    /// Index of `name`, added if new.
    pub fn intern(&mut self, name: &str) -> u16 {
        if let Some(index) = self.index(name) {
            return index;
        }
        let old = self.names.len();
        let new = old + 1;
        let mut friction = vec![f64::NAN; new * new];
        for a in 0..old {
            for b in 0..old {
                friction[a * new + b] = self.friction[a * old + b];
            }
        }
        self.names.push(name.to_owned());
        self.friction = friction;
        u16::try_from(old).expect("more than 65535 materials")
    }

    pub fn index(&self, name: &str) -> Option<u16> {
        self.names.iter().position(|n| n == name).map(|i| i as u16)
    }

    pub fn name(&self, index: u16) -> &str {
        &self.names[index as usize]
    }

    pub fn len(&self) -> usize {
        self.names.len()
    }

    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    pub fn set_friction(&mut self, a: &str, b: &str, mu: f64) {
        let (a, b) = (self.intern(a) as usize, self.intern(b) as usize);
        let n = self.names.len();
        self.friction[a * n + b] = mu;
        self.friction[b * n + a] = mu;
    }

    /// μ between two materials; NaN when the case gives none.
    #[inline]
    pub fn friction(&self, a: u16, b: u16) -> f64 {
        self.friction[a as usize * self.names.len() + b as usize]
    }

    pub fn has_friction(&self, a: u16, b: u16) -> bool {
        !self.friction(a, b).is_nan()
    }

    /// True when every given coefficient is zero: contact solvers skip all tangential work.
    pub fn frictionless(&self) -> bool {
        self.friction.iter().all(|mu| mu.is_nan() || *mu == 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_is_symmetric_and_survives_growth() {
        let mut m = Materials::default();
        m.set_friction("glass", "wall", 0.5);
        m.intern("steel");
        let (g, w, s) = (
            m.index("glass").unwrap(),
            m.index("wall").unwrap(),
            m.index("steel").unwrap(),
        );
        assert_eq!(m.friction(g, w), 0.5);
        assert_eq!(m.friction(w, g), 0.5);
        assert!(!m.has_friction(g, s));
        assert!(!m.frictionless());
    }
}
