//! Process, bead model and planning parameters.

use crate::PassError;

/// A wire-fed arc process (GMAW / MAG / SAW): what sets the bead area.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Process {
    /// Wire diameter (mm), in (0, 10].
    pub wire_diameter_mm: f64,
    /// Wire feed speed (mm/s), > 0 (8 m/min = 133.3 mm/s; see
    /// [`Process::from_wire_speed_m_min`]).
    pub wire_speed_mm_s: f64,
    /// Travel speed (mm/s), > 0.
    pub travel_speed_mm_s: f64,
    /// Deposition efficiency: the share of the wire that ends in the bead
    /// (spatter and fume losses), in (0, 1].
    pub efficiency: f64,
}

impl Process {
    /// A process with the wire speed in m/min, the unit on welding power
    /// sources (converted here, once).
    pub fn from_wire_speed_m_min(
        wire_diameter_mm: f64,
        wire_speed_m_min: f64,
        travel_speed_mm_s: f64,
        efficiency: f64,
    ) -> Self {
        Self {
            wire_diameter_mm,
            wire_speed_mm_s: wire_speed_m_min * 1000.0 / 60.0,
            travel_speed_mm_s,
            efficiency,
        }
    }

    /// Deposited volume per second (mm³/s): efficiency × wire area × wire speed.
    pub fn deposition_rate_mm3_s(&self) -> f64 {
        self.efficiency * std::f64::consts::PI * 0.25 * self.wire_diameter_mm.powi(2) * self.wire_speed_mm_s
    }

    /// Bead cross-section area (mm²) = deposition rate / travel speed.
    ///
    /// ```
    /// use weldscan_passes::Process;
    /// let p = Process::from_wire_speed_m_min(1.2, 8.0, 6.0, 0.95);
    /// assert!((p.bead_area_mm2() - 23.876).abs() < 1e-3);
    /// ```
    pub fn bead_area_mm2(&self) -> f64 {
        self.deposition_rate_mm3_s() / self.travel_speed_mm_s
    }

    /// The travel speed (mm/s) that lays a bead of `area_mm2` at this wire feed.
    pub fn travel_speed_for_area(&self, area_mm2: f64) -> f64 {
        self.deposition_rate_mm3_s() / area_mm2
    }

    /// Checks the ranges documented on the fields.
    pub fn validate(&self) -> Result<(), PassError> {
        positive("wire_diameter_mm", self.wire_diameter_mm, 10.0, "(0, 10] mm")?;
        positive("wire_speed_mm_s", self.wire_speed_mm_s, f64::MAX, "> 0 mm/s")?;
        positive("travel_speed_mm_s", self.travel_speed_mm_s, f64::MAX, "> 0 mm/s")?;
        positive("efficiency", self.efficiency, 1.0, "(0, 1]")
    }
}

impl Default for Process {
    /// 1.2 mm wire at 8 m/min, 6 mm/s travel, 95 % efficiency (a MAG fill
    /// pass): 23.9 mm² beads.
    fn default() -> Self {
        Self::from_wire_speed_m_min(1.2, 8.0, 6.0, 0.95)
    }
}

/// How the nominal bead area is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Deposit {
    /// From the process (the travel speed then adapts per bead).
    Process(Process),
    /// A bead area (mm²) given directly, [`MIN_BEAD_AREA_MM2`] to
    /// [`MAX_BEAD_AREA_MM2`].
    Area(f64),
}

impl Deposit {
    /// The nominal bead area (mm²).
    pub fn bead_area_mm2(&self) -> f64 {
        match self {
            Deposit::Process(p) => p.bead_area_mm2(),
            Deposit::Area(a) => *a,
        }
    }

    /// The process, when given.
    pub fn process(&self) -> Option<&Process> {
        match self {
            Deposit::Process(p) => Some(p),
            Deposit::Area(_) => None,
        }
    }
}

/// The order of the beads within a layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayerOrder {
    /// Outermost beads first, alternating left and right, the centre last
    /// (each bead then has a wall or a bead on one side).
    SidesToCentre,
    /// From the left flank to the right.
    LeftToRight,
}

/// Planning parameters. Lengths in mm, areas in mm², angles in rad.
///
/// # Bead model
///
/// A bead laid on a flat plate is a parabolic segment of width `w` and
/// height `h` with `w = width_to_height · h`, so its area is
/// `A = 2/3 · w · h` and `h = √(3A / (2 · width_to_height))`. Neighbours in a
/// layer overlap by `overlap · w`, so `n` beads cover
/// `w + (n − 1)(1 − overlap) w`: the layer width at mid-height sets `n`.
/// In the groove, the weld pool wets the flanks and the beads beside it and
/// the layer solidifies level (the trapezoid model of layer-by-layer
/// planning): each layer is a horizontal slab of the region to fill whose
/// area is `n` bead areas, split by vertical cuts into `n` beads of equal
/// area. The cap layer takes the rest up to the parabolic reinforcement, in
/// whole beads whose area (and so travel speed) is adjusted to fill it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PassParams {
    /// What sets the bead area.
    pub deposit: Deposit,
    /// Free bead width over height, in [1, 10] (GMAW fill beads: 2.5–4).
    pub width_to_height: f64,
    /// Overlap of neighbouring beads as a share of the bead width, in [0, 0.8].
    pub overlap: f64,
    /// Cap reinforcement height above the chord between the top edges
    /// (mm), in [0, 10].
    pub reinforcement_mm: f64,
    /// How far the cap runs past each top edge onto the plate (mm), in [0, 20].
    pub cap_overhang_mm: f64,
    /// Points on the parabolic cap crown, in [4, 256] (odd: one at the apex).
    pub crown_points: usize,
    /// The order of the beads within a layer.
    pub order: LayerOrder,
    /// Largest torch work angle from the plate normal (rad), in [0, π/3].
    pub max_work_angle: f64,
    /// A bead against a flank aims along this share of the corner bisector's
    /// tilt, in [0, 1] (0: torch along the normal).
    pub wall_tilt: f64,
    /// A section whose fill below the cap holds fewer than this many nominal
    /// beads is planned as one cap layer, in [0, 2].
    pub cap_slack_beads: f64,
    /// How much a full last fill layer is worth against the bead area's
    /// relative deviation from nominal when the fill's bead count is chosen
    /// (the nearest count or a neighbour), in [0, 1]: 0.1 takes 5 % larger
    /// beads to fill the second half of the last layer.
    pub fullness_weight: f64,
}

impl Default for PassParams {
    fn default() -> Self {
        Self {
            deposit: Deposit::Process(Process::default()),
            width_to_height: 3.0,
            overlap: 0.3,
            reinforcement_mm: 1.5,
            cap_overhang_mm: 1.5,
            crown_points: 25,
            order: LayerOrder::SidesToCentre,
            max_work_angle: 20f64.to_radians(),
            wall_tilt: 0.5,
            cap_slack_beads: 0.5,
            fullness_weight: 0.1,
        }
    }
}

impl PassParams {
    /// Checks the ranges documented on the fields.
    pub fn validate(&self) -> Result<(), PassError> {
        match &self.deposit {
            Deposit::Process(p) => {
                p.validate()?;
                // The process's bead must be one a torch can lay.
                within(
                    "bead area of the process (deposition rate / travel speed)",
                    p.bead_area_mm2(),
                    MIN_BEAD_AREA_MM2,
                    MAX_BEAD_AREA_MM2,
                    "[0.01, 1e4] mm²",
                )?
            }
            Deposit::Area(a) => within(
                "bead_area_mm2",
                *a,
                MIN_BEAD_AREA_MM2,
                MAX_BEAD_AREA_MM2,
                "[0.01, 1e4] mm²",
            )?,
        }
        within("width_to_height", self.width_to_height, 1.0, 10.0, "[1, 10]")?;
        within("overlap", self.overlap, 0.0, 0.8, "[0, 0.8]")?;
        within("reinforcement_mm", self.reinforcement_mm, 0.0, 10.0, "[0, 10] mm")?;
        within("cap_overhang_mm", self.cap_overhang_mm, 0.0, 20.0, "[0, 20] mm")?;
        within("crown_points", self.crown_points as f64, 4.0, 256.0, "[4, 256]")?;
        within(
            "max_work_angle",
            self.max_work_angle,
            0.0,
            std::f64::consts::FRAC_PI_3,
            "[0, π/3] rad",
        )?;
        within("wall_tilt", self.wall_tilt, 0.0, 1.0, "[0, 1]")?;
        within("cap_slack_beads", self.cap_slack_beads, 0.0, 2.0, "[0, 2]")?;
        within("fullness_weight", self.fullness_weight, 0.0, 1.0, "[0, 1]")
    }

    /// The nominal bead area (mm²).
    pub fn bead_area_mm2(&self) -> f64 {
        self.deposit.bead_area_mm2()
    }

    /// Free bead height and width (mm) for a bead of `area` (mm²).
    pub fn bead_size(&self, area: f64) -> (f64, f64) {
        let h = (1.5 * area / self.width_to_height).sqrt();
        (h, self.width_to_height * h)
    }

    /// Beads that cover a layer `width` mm wide (at least 1).
    pub fn beads_for_width(&self, width: f64) -> usize {
        let (_, w) = self.bead_size(self.bead_area_mm2());
        let pitch = w * (1.0 - self.overlap);
        (((width - w) / pitch).round() + 1.0).clamp(1.0, 1e4) as usize
    }
}

/// Smallest bead cross-section accepted (mm²).
pub const MIN_BEAD_AREA_MM2: f64 = 0.01;

/// Largest bead cross-section accepted (mm²).
pub const MAX_BEAD_AREA_MM2: f64 = 1e4;

fn within(name: &'static str, value: f64, lo: f64, hi: f64, range: &'static str) -> Result<(), PassError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(PassError::BadParameter { name, value, range })
    }
}

fn positive(name: &'static str, value: f64, hi: f64, range: &'static str) -> Result<(), PassError> {
    if value.is_finite() && value > 0.0 && value <= hi {
        Ok(())
    } else {
        Err(PassError::BadParameter { name, value, range })
    }
}
