//! Plastic memory of one limiter contact (paper section 6 and DESIGN.md "plastic memory"):
//! crush is permanent; below the maximum crush the force follows an elastic line.
//!
//! * loading (crush d >= d_max, crush rate v > 0): F = z(theta, d, v) f(theta, d);
//! * below the maximum: F = F_max - k_u (d_max - d), clipped at 0, where F_max = z(0) f(d_max)
//!   is frozen at the turn-around (continuous there because z(v = 0) = z(0)), and k_u is the
//!   deck's unloading stiffness or, where the curve is stiffer (lock-up), the curve's tangent
//!   z(0) f'(d_max): the line never returns more energy than the curve stored;
//! * reloading past d_max returns to the plastic curve.
//!
//! The phase changes are events located by the integrator; this type only evaluates the force
//! in a given phase and supplies the event functions.

use super::LimiterModel;

/// Crush (m) at which a loading contact evaluates f at d = 0: the right limit f(0+), so that a
/// curve with f(0+) > 0 (a constant force) acts from the first instant of contact.
const D_FIRST: f64 = 1e-12;

/// Loading state of one contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Phase {
    /// on the static curve times the dynamic multiplier
    Plastic,
    /// on the elastic line below the maximum crush (also: not yet touched, d_max = 0)
    Elastic,
}

/// Plastic memory of one contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Contact {
    /// current phase
    pub phase: Phase,
    /// maximum crush reached (m)
    pub d_max: f64,
    /// force at the last turn-around, z(0) f(d_max) (N)
    pub f_max: f64,
    /// unloading stiffness k_u (N/m) of the current line, may be infinite (rigid unloading):
    /// the deck's, or the curve's tangent at the last turn if that is stiffer
    pub k_u: f64,
    /// the deck's unloading stiffness (N/m)
    pub k_deck: f64,
}

/// Event kinds of a contact, in the order [`Contact::events`] writes them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ContactEvent {
    /// plastic: crush rate falls through zero (maximum crush, loading -> unloading)
    Turn,
    /// elastic: crush rises through d_max (reload onto the plastic curve, or first contact)
    Reload,
    /// elastic: crush falls below the zero-force point of the elastic line (separation)
    Separate,
    /// elastic: crush rises through the zero-force point (re-contact on the elastic line)
    Recontact,
}

impl Contact {
    /// A contact not yet touched: elastic phase with d_max = 0 and F_max = 0, so it is force-free
    /// for d < 0 and switches to plastic when d rises through 0.
    pub fn untouched(k_u: f64) -> Self {
        Contact {
            phase: Phase::Elastic,
            d_max: 0.0,
            f_max: 0.0,
            k_u,
            k_deck: k_u,
        }
    }

    /// A contact starting to load now (first contact at d = 0).
    pub fn loading(k_u: f64) -> Self {
        Contact {
            phase: Phase::Plastic,
            d_max: 0.0,
            f_max: 0.0,
            k_u,
            k_deck: k_u,
        }
    }

    /// Crush of zero force on the elastic line: d_sep = d_max - F_max / k_u.
    pub fn d_sep(&self) -> f64 {
        if self.k_u.is_finite() && self.k_u > 0.0 {
            self.d_max - self.f_max / self.k_u
        } else {
            self.d_max
        }
    }

    /// Contact force (N) at own angle `theta`, crush `d` and crush rate `v`.
    pub fn force(&self, lim: &dyn LimiterModel, theta: f64, d: f64, v: f64) -> f64 {
        match self.phase {
            Phase::Plastic => {
                if d < 0.0 {
                    0.0
                } else {
                    // at d = 0 while loading: the right limit f(0+)
                    let d = d.max(D_FIRST);
                    lim.dynamic_factor(theta, d, v.max(0.0)) * lim.static_force(theta, d)
                }
            }
            Phase::Elastic => self.elastic_force(d),
        }
    }

    /// Force on the elastic line: max(0, F_max - k_u (d_max - d)); a rigid line (k_u infinite)
    /// carries F_max at d > d_max and nothing at or below it.
    pub fn elastic_force(&self, d: f64) -> f64 {
        if self.f_max <= 0.0 {
            return 0.0;
        }
        if self.k_u.is_finite() {
            (self.f_max - self.k_u * (self.d_max - d)).max(0.0)
        } else if d > self.d_max {
            self.f_max
        } else {
            0.0
        }
    }

    /// A rigid unloading line (k_u infinite) leaves the force at zero as soon as the crush
    /// rate turns: the turn-around is then also the separation.
    pub fn rigid(&self) -> bool {
        !(self.k_u.is_finite() && self.k_u > 0.0)
    }

    /// Elastic energy recoverable from the current force F: F^2 / (2 k_u) (0 for rigid
    /// unloading).
    pub fn elastic_energy(&self, force: f64) -> f64 {
        if self.k_u.is_finite() && self.k_u > 0.0 {
            force * force / (2.0 * self.k_u)
        } else {
            0.0
        }
    }

    /// The event kinds active in the current phase.
    pub fn active_events(&self) -> &'static [ContactEvent] {
        match self.phase {
            Phase::Plastic => &[ContactEvent::Turn],
            Phase::Elastic => {
                if self.d_sep() < self.d_max {
                    &[
                        ContactEvent::Reload,
                        ContactEvent::Separate,
                        ContactEvent::Recontact,
                    ]
                } else {
                    &[ContactEvent::Reload]
                }
            }
        }
    }

    /// Event function value of `kind` at crush `d` and crush rate `v`.
    pub fn event_value(&self, kind: ContactEvent, d: f64, v: f64) -> f64 {
        match kind {
            ContactEvent::Turn => v,
            ContactEvent::Reload => d - self.d_max,
            ContactEvent::Separate | ContactEvent::Recontact => d - self.d_sep(),
        }
    }

    /// Apply the phase change of `kind`, at own angle `theta` and crush `d`.
    pub fn apply(&mut self, kind: ContactEvent, lim: &dyn LimiterModel, theta: f64, d: f64) {
        match kind {
            ContactEvent::Turn => {
                self.d_max = self.d_max.max(d);
                let z0 = lim.dynamic_factor(theta, self.d_max, 0.0);
                self.f_max = z0 * lim.static_force(theta, self.d_max);
                // never softer than the curve: a softer line would return more than it stored
                // (and no softer than the secant F / d, so that a plateau's springback
                // F^2 / (2 k) stays within F d / 2)
                let tangent = (z0 * lim.force_tangent(theta, self.d_max))
                    .max(self.f_max / self.d_max.max(1e-12));
                self.k_u = if tangent > self.k_deck {
                    tangent
                } else {
                    self.k_deck
                };
                self.phase = Phase::Elastic;
            }
            ContactEvent::Reload => {
                self.phase = Phase::Plastic;
            }
            ContactEvent::Separate | ContactEvent::Recontact => {}
        }
    }
}

/// Direction of each contact event.
pub(crate) fn event_direction(kind: ContactEvent) -> super::ode::Direction {
    use super::ode::Direction;
    match kind {
        ContactEvent::Turn | ContactEvent::Separate => Direction::Falling,
        ContactEvent::Reload | ContactEvent::Recontact => Direction::Rising,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// f = k d with z = 1 + 0.1 v.
    struct Lin(f64);
    impl LimiterModel for Lin {
        fn support_depth(&self, _th: f64) -> f64 {
            1.0
        }
        fn contact_arm(&self, _th: f64, _d: f64) -> f64 {
            0.0
        }
        fn static_force(&self, _th: f64, d: f64) -> f64 {
            if d > 0.0 {
                self.0 * d
            } else {
                0.0
            }
        }
        fn crush_split(&self, _th: f64, d: f64) -> (f64, f64) {
            (d, 0.0)
        }
        fn available_crush(&self, _th: f64) -> f64 {
            1.0
        }
        fn dynamic_factor(&self, _th: f64, _d: f64, v: f64) -> f64 {
            1.0 + 0.1 * v
        }
        fn unloading_stiffness(&self) -> f64 {
            10.0 * self.0
        }
    }

    #[test]
    fn plastic_memory_cycle() {
        let lim = Lin(100.0);
        let mut c = Contact::loading(lim.unloading_stiffness());
        // loading at 2 m/s: z = 1.2
        assert!((c.force(&lim, 0.0, 0.5, 2.0) - 60.0).abs() < 1e-12);
        // turn-around at d = 0.5: F_max = z(0) f(0.5) = 50, continuous with v -> 0
        c.apply(ContactEvent::Turn, &lim, 0.0, 0.5);
        assert_eq!(c.phase, Phase::Elastic);
        assert!((c.f_max - 50.0).abs() < 1e-12);
        assert!((c.force(&lim, 0.0, 0.5, 0.0) - 50.0).abs() < 1e-12);
        // elastic line: 50 - 1000 (0.5 - d), zero at d_sep = 0.45, clipped below
        assert!((c.force(&lim, 0.0, 0.48, -1.0) - 30.0).abs() < 1e-9);
        assert!((c.d_sep() - 0.45).abs() < 1e-12);
        assert_eq!(c.force(&lim, 0.0, 0.40, -1.0), 0.0);
        assert!((c.elastic_energy(30.0) - 0.45).abs() < 1e-12);
        assert_eq!(c.active_events().len(), 3);
        // reload past d_max goes back to the plastic curve
        assert!(c.event_value(ContactEvent::Reload, 0.5 + 1e-9, 1.0) > 0.0);
        c.apply(ContactEvent::Reload, &lim, 0.0, 0.5);
        assert_eq!(c.phase, Phase::Plastic);
        assert!((c.force(&lim, 0.0, 0.6, 1.0) - 66.0).abs() < 1e-9);
    }

    #[test]
    fn rigid_line_is_force_free_below_the_maximum() {
        let lim = Lin(100.0);
        let mut c = Contact::loading(f64::INFINITY);
        assert!(c.rigid());
        c.apply(ContactEvent::Turn, &lim, 0.0, 0.5);
        assert_eq!(c.d_sep(), c.d_max);
        assert_eq!(c.force(&lim, 0.0, 0.5, 0.0), 0.0);
        assert_eq!(c.force(&lim, 0.0, 0.4999, -1.0), 0.0);
        assert_eq!(c.elastic_energy(50.0), 0.0);
        assert_eq!(c.active_events(), &[ContactEvent::Reload]);
        // an untouched contact is force-free until the crush rises through zero
        let u = Contact::untouched(1e3);
        assert_eq!(u.force(&lim, 0.0, -0.1, 5.0), 0.0);
        assert!(u.event_value(ContactEvent::Reload, -0.1, 5.0) < 0.0);
    }
}
