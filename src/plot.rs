//! Figures as SVG: a small description of panels and series, drawn with
//! `plotters`' SVG backend (no system fonts needed: text stays text).
//!
//! Every stage's `--plot` builds a [`Figure`] and calls [`Figure::to_svg`];
//! the demo report inlines the same SVGs.

use plotters::prelude::*;

use crate::error::{Error, Result};

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A thin line (repetitions, raw data).
    Thin,
    /// A thick line (the result).
    Thick,
    /// A dashed-looking thin line of small dots (references).
    Dotted,
    /// Filled circles (interval averages, targets).
    Dots,
    /// Crosses (achieved values).
    Crosses,
    /// Filled squares of 14 px.
    Squares,
    /// A filled, translucent polygon through the points (wall cells).
    Area,
}

/// One series of a panel.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend entry; `None` keeps it out of the legend.
    pub label: Option<String>,
    /// The points, in data units.
    pub points: Vec<(f64, f64)>,
    /// How to draw it.
    pub style: Style,
    /// Index into the palette.
    pub color: usize,
}

/// One chart.
#[derive(Debug, Clone, Default)]
pub struct Panel {
    /// Caption above the chart.
    pub title: String,
    /// X axis label, with unit.
    pub x_label: String,
    /// Y axis label, with unit.
    pub y_label: String,
    /// The data.
    pub series: Vec<Series>,
    /// Same scale on both axes (spatial views).
    pub equal_axes: bool,
    /// Fixed y range, or `None` to fit the data.
    pub y_range: Option<(f64, f64)>,
}

/// Panels on a grid under one title.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Title over the whole figure.
    pub title: String,
    /// The charts, row by row.
    pub panels: Vec<Panel>,
    /// Charts per row.
    pub columns: usize,
    /// Size of one panel in pixels.
    pub panel_size: (u32, u32),
}

/// A qualitative palette that stays readable on white.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The palette colour `i` (wrapping).
#[must_use]
pub fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// An axis label from a column name: `x_mm` → `x (mm)`, `painted_pct` →
/// `painted (%)`; names without a known unit suffix stay as they are.
#[must_use]
pub fn label_with_unit(name: &str) -> String {
    crate::series::unit(name).map_or_else(
        || name.to_owned(),
        |(base, unit)| format!("{base} ({unit})"),
    )
}

fn plot_error(e: impl std::fmt::Display) -> Error {
    Error::InvalidValue {
        name: "plot".into(),
        message: e.to_string(),
    }
}

/// Largest magnitude an axis reaches: its width stays finite. Values
/// beyond it (near `f64::MAX`) are drawn at the edge.
const AXIS_LIMIT: f64 = 1e300;

/// The data range of some values, padded by 5 %, never empty, within
/// ±[`AXIS_LIMIT`].
fn padded(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let (lo, hi) = (
        lo.clamp(-AXIS_LIMIT, AXIS_LIMIT),
        hi.clamp(-AXIS_LIMIT, AXIS_LIMIT),
    );
    // A constant (one x value, say) gets a range of its own size around
    // it, not a sliver whose ticks all read the same.
    let tiny = 1e-9 * lo.abs().max(1.0);
    if hi - lo <= tiny {
        let half = 0.1 * lo.abs().max(1.0);
        return (lo - half, hi + half);
    }
    let span = hi - lo;
    (lo - 0.05 * span, hi + 0.05 * span)
}

impl Panel {
    /// `aspect` is the plot area's width over its height, in pixels.
    fn ranges(&self, aspect: f64) -> ((f64, f64), (f64, f64)) {
        let xs = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.0))
        };
        let ys = || {
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
        };
        let (mut x, mut y) = (padded(xs()), padded(ys()));
        if let Some(r) = self.y_range {
            y = r;
        }
        if self.equal_axes {
            // One data unit spans as many pixels on both axes.
            let half_y = ((x.1 - x.0) / aspect).max(y.1 - y.0) / 2.0;
            let half_x = half_y * aspect;
            let (cx, cy) = (f64::midpoint(x.0, x.1), f64::midpoint(y.0, y.1));
            x = (cx - half_x, cx + half_x);
            y = (cy - half_y, cy + half_y);
        }
        (x, y)
    }

    /// The legend's size as fractions of the plot area (`plot` pixels):
    /// plotters draws 12 px labels one per entry, after an 18 px swatch.
    fn legend_fraction(&self, plot: (u32, u32)) -> Option<(f64, f64)> {
        let labels: Vec<&String> = self
            .series
            .iter()
            .filter_map(|s| s.label.as_ref())
            .collect();
        if labels.is_empty() {
            return None;
        }
        let chars = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
        let width = 7.0 * chars as f64 + 50.0;
        let height = 17.0 * labels.len() as f64 + 14.0;
        Some((
            (width / f64::from(plot.0.max(1))).min(1.0),
            (height / f64::from(plot.1.max(1))).min(0.9),
        ))
    }

    /// The legend corner that covers the fewest data points, and how
    /// many it covers, for a legend of `size` (fractions of the plot).
    fn legend_corner(
        &self,
        x: (f64, f64),
        y: (f64, f64),
        size: (f64, f64),
    ) -> (SeriesLabelPosition, usize) {
        let corners = [
            (SeriesLabelPosition::UpperRight, true, true),
            (SeriesLabelPosition::UpperLeft, false, true),
            (SeriesLabelPosition::LowerRight, true, false),
            (SeriesLabelPosition::LowerLeft, false, false),
        ];
        // The box with a margin of 3 % around it.
        let (fw, fh) = (size.0 + 0.03, size.1 + 0.03);
        let covered = |right: bool, upper: bool| {
            self.series
                .iter()
                .flat_map(|s| &s.points)
                .filter(|(px, py)| {
                    let u = (px - x.0) / (x.1 - x.0);
                    let v = (py - y.0) / (y.1 - y.0);
                    (if right { u > 1.0 - fw } else { u < fw })
                        && (if upper { v > 1.0 - fh } else { v < fh })
                })
                .count()
        };
        corners
            .into_iter()
            .map(|(corner, right, upper)| (corner, covered(right, upper)))
            .min_by_key(|c| c.1)
            .unwrap_or((SeriesLabelPosition::UpperRight, 0))
    }

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<()> {
        let (w, h) = area.dim_in_pixel();
        let aspect = f64::from(w.saturating_sub(62 + 16).max(1))
            / f64::from(h.saturating_sub(38 + 16 + 24).max(1));
        let ((mut x0, mut x1), (y0, mut y1)) = self.ranges(aspect);
        let plot = (w.saturating_sub(62 + 16), h.saturating_sub(38 + 16 + 24));
        // The legend goes where it covers no data; where every corner
        // would, the y range grows upwards by the legend's height (the x
        // range too, around its centre, on equal axes) and it goes there.
        let legend_at = self.legend_fraction(plot).map(|size| {
            let (corner, covered) = self.legend_corner((x0, x1), (y0, y1), size);
            if covered == 0 || self.y_range.is_some() {
                return corner;
            }
            let grow = 1.0 / (1.0 - (size.1 + 0.03));
            y1 = y0 + (y1 - y0) * grow;
            if self.equal_axes {
                let (c, half) = (f64::midpoint(x0, x1), 0.5 * (x1 - x0) * grow);
                (x0, x1) = (c - half, c + half);
            }
            SeriesLabelPosition::UpperRight
        });
        let mut chart = ChartBuilder::on(area)
            .caption(&self.title, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(38)
            .y_label_area_size(62)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(plot_error)?;
        let mut legend = false;
        for s in &self.series {
            let c = color(s.color);
            let edge = |v: f64| v.clamp(-AXIS_LIMIT, AXIS_LIMIT);
            let pts = s.points.iter().map(|&(x, y)| (edge(x), edge(y)));
            let drawn = match s.style {
                Style::Thin => chart.draw_series(LineSeries::new(pts, c.stroke_width(1))),
                Style::Thick => chart.draw_series(LineSeries::new(pts, c.stroke_width(3))),
                Style::Dotted => {
                    // Dots 6 px apart on the page, whatever the data's
                    // spacing (closer, they read as a solid line).
                    let mut last: Option<(i32, i32)> = None;
                    let kept: Vec<(f64, f64)> = pts
                        .filter(|p| {
                            let at = chart.backend_coord(p);
                            let far = last
                                .is_none_or(|l| (at.0 - l.0).pow(2) + (at.1 - l.1).pow(2) >= 36);
                            if far {
                                last = Some(at);
                            }
                            far
                        })
                        .collect();
                    chart.draw_series(kept.into_iter().map(|p| Circle::new(p, 1, c.filled())))
                }
                Style::Dots => chart.draw_series(pts.map(|p| Circle::new(p, 4, c.filled()))),
                Style::Crosses => {
                    chart.draw_series(pts.map(|p| Cross::new(p, 5, c.stroke_width(2))))
                }
                Style::Squares => {
                    chart.draw_series(pts.map(|p| {
                        EmptyElement::at(p) + Rectangle::new([(-7, -7), (7, 7)], c.filled())
                    }))
                }
                Style::Area => chart.draw_series(std::iter::once(Polygon::new(
                    pts.collect::<Vec<_>>(),
                    c.mix(0.45).filled(),
                ))),
            }
            .map_err(plot_error)?;
            if let Some(label) = &s.label {
                legend = true;
                let style = s.style;
                drawn.label(label).legend(move |(x, y)| match style {
                    Style::Thin | Style::Thick => {
                        PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)).into_dyn()
                    }
                    // A hairline: thinner than the solid lines' swatches.
                    Style::Dotted => {
                        PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(1)).into_dyn()
                    }
                    Style::Crosses => Cross::new((x + 9, y), 4, c.stroke_width(2)).into_dyn(),
                    Style::Dots | Style::Squares | Style::Area => {
                        Circle::new((x + 9, y), 4, c.filled()).into_dyn()
                    }
                });
            }
        }
        if legend {
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(200, 200, 200))
                .label_font(("sans-serif", 12))
                .position(legend_at.unwrap_or(SeriesLabelPosition::UpperRight))
                .draw()
                .map_err(plot_error)?;
        }
        Ok(())
    }
}

impl Figure {
    /// A figure of `panels` in `columns` columns, 460×300 px each (a lone
    /// panel gets 640×380).
    #[must_use]
    pub fn new(title: impl Into<String>, panels: Vec<Panel>, columns: usize) -> Self {
        let panel_size = if panels.len() == 1 {
            (640, 380)
        } else {
            (460, 300)
        };
        Self {
            title: title.into(),
            panels,
            columns: columns.max(1),
            panel_size,
        }
    }

    /// The figure as an SVG document.
    ///
    /// # Errors
    /// [`Error::InvalidValue`] if plotters fails (it does not for finite
    /// data).
    pub fn to_svg(&self) -> Result<String> {
        let columns = self.columns.min(self.panels.len().max(1));
        let rows = self.panels.len().div_ceil(columns).max(1);
        // Wide enough for every caption and the title (sans-serif runs at
        // about 0.6 of its size per character): a text wider than its
        // area is clipped on both sides.
        let text_width =
            |text: &str, size: f64| (0.6 * size * text.chars().count() as f64) as u32 + 24;
        let panel_width = self
            .panels
            .iter()
            .map(|p| text_width(&p.title, 16.0))
            .fold(self.panel_size.0, u32::max);
        let size = (
            (panel_width * columns as u32).max(text_width(&self.title, 20.0)),
            self.panel_size.1 * rows as u32 + 40,
        );
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            root.fill(&WHITE).map_err(plot_error)?;
            let root = root
                .titled(&self.title, ("sans-serif", 20))
                .map_err(plot_error)?;
            let areas = root.split_evenly((rows, columns));
            for (panel, area) in self.panels.iter().zip(&areas) {
                panel.draw(area)?;
            }
            root.present().map_err(plot_error)?;
        }
        Ok(svg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_from_column_names() {
        assert_eq!(label_with_unit("x_mm"), "x (mm)");
        assert_eq!(label_with_unit("painted_pct"), "painted (%)");
        assert_eq!(label_with_unit("v0"), "v0");
        assert_eq!(label_with_unit("_mm"), "_mm");
    }

    #[test]
    fn renders_every_style_to_svg_text() {
        let styles = [
            Style::Thin,
            Style::Thick,
            Style::Dotted,
            Style::Dots,
            Style::Crosses,
            Style::Squares,
            Style::Area,
        ];
        let panel = Panel {
            title: "panel".into(),
            x_label: "t (s)".into(),
            y_label: "x (mm)".into(),
            series: styles
                .iter()
                .enumerate()
                .map(|(i, &style)| Series {
                    label: Some(format!("s{i}")),
                    points: vec![(0.0, i as f64), (1.0, i as f64 + 1.0)],
                    style,
                    color: i,
                })
                .collect(),
            equal_axes: true,
            y_range: None,
        };
        let svg = Figure::new("fig", vec![panel.clone(), Panel::default()], 2)
            .to_svg()
            .unwrap();
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        for text in ["fig", "panel", "t (s)", "x (mm)", "s5", "s6"] {
            assert!(svg.contains(text), "{text} missing");
        }
    }

    #[test]
    fn values_near_f64_max_are_drawn_at_the_edge() {
        // A range from -1e308 to f64::MAX once hung the tick computation.
        for points in [
            vec![(0.0, -1e308), (1.0, f64::MAX)],
            vec![(-f64::MAX, 1e308), (f64::MAX, 1e308)],
        ] {
            let panel = Panel {
                series: vec![Series {
                    label: None,
                    points,
                    style: Style::Thin,
                    color: 0,
                }],
                ..Panel::default()
            };
            let svg = Figure::new("huge", vec![panel], 1).to_svg().unwrap();
            assert!(svg.trim_end().ends_with("</svg>"));
        }
    }
}
