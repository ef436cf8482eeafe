//! Small, general line plots as SVG strings: several series, axis labels with units, a title, a
//! legend and optional horizontal limit lines (e.g. the 60 g design limit). Used for accelerogram
//! overlays and by the HTML report.
//!
//! Drawn with `plotters`' SVG backend (no default features: SVG text needs no fonts, the text
//! extent used for layout is plotters' built-in estimate).
//!
//! ```
//! use caskdrop::plot::{LinePlot, Series};
//! let svg = LinePlot::new("Drop test", "time [ms]", "deceleration [g]")
//!     .with_series(Series::new("A1", vec![(0.0, 0.0), (20.0, 50.0), (40.0, 0.0)]))
//!     .with_limit("limit 60 g", 60.0)
//!     .to_svg()
//!     .unwrap();
//! assert!(svg.starts_with("<svg"));
//! ```

use plotters::prelude::*;

/// Colours cycled over the series (Tableau 10).
const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

/// Why a plot cannot be drawn.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// No finite point in any series.
    #[error("plot '{0}': no finite data to draw")]
    NoData(String),
    /// The backend failed.
    #[error("plot '{title}': drawing failed: {reason}")]
    Backend {
        /// the plot title
        title: String,
        /// the backend's message
        reason: String,
    },
}

/// One named curve (x, y); a non-finite point breaks the line into separate runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// legend entry
    pub name: String,
    /// points
    pub points: Vec<(f64, f64)>,
    /// dashed line (e.g. a prediction over a measurement)
    pub dashed: bool,
}

impl Series {
    /// A solid series.
    pub fn new(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            name: name.into(),
            points,
            dashed: false,
        }
    }

    /// The same series drawn dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
}

/// A horizontal line y = value across the plot, with a legend label.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitLine {
    /// legend entry
    pub label: String,
    /// ordinate
    pub value: f64,
}

/// A line plot.
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    /// title
    pub title: String,
    /// abscissa label with unit, e.g. `time [ms]`
    pub x_label: String,
    /// ordinate label with unit, e.g. `deceleration [g]`
    pub y_label: String,
    /// curves
    pub series: Vec<Series>,
    /// horizontal limit lines
    pub limits: Vec<LimitLine>,
    /// vertical marker lines x = value (e.g. the CG-over-corner angle)
    pub markers: Vec<LimitLine>,
    /// size in pixels (width, height)
    pub size: (u32, u32),
}

/// Range [lo, hi] of the values, widened by 5 % (or by 1 if flat).
fn padded_range(v: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
            (l.min(x), h.max(x))
        });
    if !lo.is_finite() {
        return None;
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 1.0 };
    Some((lo - pad, hi + pad))
}

impl LinePlot {
    /// An empty 800 x 480 plot.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        LinePlot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            limits: Vec::new(),
            markers: Vec::new(),
            size: (800, 480),
        }
    }

    /// Add a series.
    pub fn with_series(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }

    /// Add a horizontal limit line.
    pub fn with_limit(mut self, label: impl Into<String>, value: f64) -> Self {
        self.limits.push(LimitLine {
            label: label.into(),
            value,
        });
        self
    }

    /// Add a vertical marker line x = `value` with a legend label.
    pub fn with_marker(mut self, label: impl Into<String>, value: f64) -> Self {
        self.markers.push(LimitLine {
            label: label.into(),
            value,
        });
        self
    }

    /// Set the size in pixels.
    pub fn with_size(mut self, width: u32, height: u32) -> Self {
        self.size = (width.max(200), height.max(150));
        self
    }

    /// Data ranges: x over the series; y over the series and the limit lines.
    fn ranges(&self) -> Option<((f64, f64), (f64, f64))> {
        let pts = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter())
                .filter(|p| p.0.is_finite() && p.1.is_finite())
        };
        let x = padded_range(
            pts()
                .map(|p| p.0)
                .chain(self.markers.iter().map(|l| l.value)),
        )?;
        let y = padded_range(
            pts()
                .map(|p| p.1)
                .chain(self.limits.iter().map(|l| l.value)),
        )?;
        Some((x, y))
    }

    /// Render to an SVG document.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        let ((x0, x1), (y0, y1)) = self
            .ranges()
            .ok_or_else(|| PlotError::NoData(self.title.clone()))?;
        let mut buf = String::new();
        self.draw(&mut buf, x0..x1, y0..y1)
            .map_err(|reason| PlotError::Backend {
                title: self.title.clone(),
                reason,
            })?;
        Ok(buf)
    }

    fn draw(
        &self,
        buf: &mut String,
        xr: std::ops::Range<f64>,
        yr: std::ops::Range<f64>,
    ) -> Result<(), String> {
        let e = |e: &dyn std::fmt::Display| e.to_string();
        let root = SVGBackend::with_string(buf, self.size).into_drawing_area();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .build_cartesian_2d(xr.clone(), yr.clone())
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|x| e(&x))?;
        for (k, s) in self.series.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let style = color.stroke_width(2);
            // a non-finite point breaks the line: each finite run is drawn as its own polyline
            let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for &p in &s.points {
                if p.0.is_finite() && p.1.is_finite() {
                    if let Some(r) = runs.last_mut() {
                        r.push(p);
                    }
                } else if runs.last().is_some_and(|r| !r.is_empty()) {
                    runs.push(Vec::new());
                }
            }
            for (j, pts) in runs.into_iter().filter(|r| !r.is_empty()).enumerate() {
                // a run of one point has no line to draw: mark it
                if pts.len() == 1 {
                    chart
                        .draw_series(std::iter::once(Circle::new(pts[0], 3, color.filled())))
                        .map_err(|x| e(&x))?;
                }
                let anno = if s.dashed {
                    chart.draw_series(DashedLineSeries::new(pts, 8, 5, style))
                } else {
                    chart.draw_series(LineSeries::new(pts, style))
                }
                .map_err(|x| e(&x))?;
                if j == 0 {
                    anno.label(s.name.as_str()).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
                }
            }
        }
        for l in &self.limits {
            let style = RED.stroke_width(1);
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(xr.start, l.value), (xr.end, l.value)],
                    6,
                    4,
                    style,
                ))
                .map_err(|x| e(&x))?
                .label(l.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        for l in &self.markers {
            let style = BLACK.mix(0.6).stroke_width(1);
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(l.value, yr.start), (l.value, yr.end)],
                    3,
                    3,
                    style,
                ))
                .map_err(|x| e(&x))?
                .label(l.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        if !self.series.is_empty() || !self.limits.is_empty() {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(|x| e(&x))?;
        }
        root.present().map_err(|x| e(&x))?;
        Ok(())
    }
}
