//! Where things go on a canvas and on the screen: the plotted area, the canvas's size and pixel
//! ratio, how wide a text is and how titles, ticks and legends fit, the texts a canvas reports,
//! and where the readout's card goes beside the point it explains.

/// Where a panel's plotted area lies on its canvas (canvas pixels) and the x range it shows: what
/// maps a pointer to a slot and a slot to the cursor's position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotArea {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
    /// The canvas size in its own pixels.
    pub width: f64,
    pub height: f64,
    /// The x axis runs from 0 to this, in days.
    pub x_max_days: f64,
}

impl PlotArea {
    /// The x value (days) at a canvas pixel column.
    pub fn days_at(&self, px: f64) -> f64 {
        (px - self.x0) / (self.x1 - self.x0).max(1.0) * self.x_max_days
    }

    /// The canvas pixel column of an x value (days).
    pub fn px_at(&self, days: f64) -> f64 {
        self.x0 + days / self.x_max_days.max(1e-9) * (self.x1 - self.x0)
    }
}

/// How big to draw: the canvas's CSS width and the device's pixels per CSS pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    pub css_width: f64,
    pub pixel_ratio: f64,
}

impl Layout {
    /// The layout of a canvas as the page shows it (960 CSS px when not laid out yet).
    pub fn of(canvas: &web_sys::HtmlCanvasElement) -> Self {
        let css_width = match canvas.client_width() {
            w if w > 0 => f64::from(w),
            _ => 960.0,
        };
        let pixel_ratio = web_sys::window()
            .map(|w| w.device_pixel_ratio())
            .filter(|r| r.is_finite() && *r >= 1.0)
            .unwrap_or(1.0)
            .min(3.0);
        Self {
            css_width,
            pixel_ratio,
        }
    }

    /// Narrow screens (phones) get taller plots, fewer ticks and shorter labels.
    pub fn narrow(&self) -> bool {
        self.css_width < 600.0
    }

    /// CSS pixels to canvas pixels.
    pub(super) fn px(&self, css: f64) -> i32 {
        (css * self.pixel_ratio).round() as i32
    }
}

/// Rough width of a text in CSS pixels (canvas text cannot be measured before drawing): on the
/// generous side (wide sans-serif fonts, capitals), so that what is laid out by it fits.
pub(super) fn text_width(text: &str, font_px: f64) -> f64 {
    text.chars().count() as f64 * font_px * 0.6
}

/// `text` broken at spaces into lines of at most `max_width` CSS px (a word longer than a line
/// gets a line of its own): a chart's title wraps instead of running off a narrow canvas.
pub fn wrap_text(text: &str, max_width: f64, font_px: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        match lines.last_mut() {
            Some(line) if text_width(&format!("{line} {word}"), font_px) <= max_width => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// Whether a tick label centred at `x` (CSS px) lies wholly on a canvas `width` wide: a label
/// that would be cut at the edge (the week's last day on a tablet) is left out.
pub fn tick_fits(x: f64, label: &str, font_px: f64, width: f64) -> bool {
    let half = text_width(label, font_px) / 2.0;
    x - half >= 0.0 && x + half <= width
}

/// A text drawn on a canvas, in CSS px from its left edge: left-aligned at `x`, or centred on it.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawnText {
    pub text: String,
    pub x: f64,
    pub font_px: f64,
    pub centred: bool,
}

/// The texts a canvas shows, as JSON for its `data-texts` attribute: a canvas is only pixels, so
/// this says what was laid out where (the browser test measures each text with the real font).
pub fn drawn_texts_json(texts: &[DrawnText]) -> String {
    let items: Vec<serde_json::Value> = texts
        .iter()
        .map(|t| {
            serde_json::json!({
                "text": t.text,
                "x": (t.x * 10.0).round() / 10.0,
                "font": t.font_px,
                "centred": t.centred,
            })
        })
        .collect();
    serde_json::Value::Array(items).to_string()
}

/// The legend entries laid out in rows across `width`: (row, x offset) per entry.
pub(super) fn legend_rows(
    names: &[String],
    width: f64,
    font_px: f64,
) -> (Vec<(usize, f64)>, usize) {
    let mut row = 0;
    let mut x = 0.0;
    let mut at = Vec::with_capacity(names.len());
    for name in names {
        let w = 26.0 + text_width(name, font_px) + 14.0;
        if x > 0.0 && x + w > width {
            row += 1;
            x = 0.0;
        }
        at.push((row, x));
        x += w;
    }
    (at, if names.is_empty() { 0 } else { row + 1 })
}

/// Width of the y-axis labels, CSS px: the same on every panel, so their x axes line up.
pub(super) const Y_LABEL_AREA: f64 = 56.0;

/// Where the readout's card goes in the viewport (CSS px), clear of the point it explains.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CardPlacement {
    pub left: f64,
    pub top: f64,
    pub width: f64,
    /// The card scrolls inside this height (it never grows out of the viewport).
    pub max_height: f64,
}

/// The least distance of the card from the viewport's edges and from the point, CSS px.
pub const CARD_MARGIN: f64 = 8.0;
/// From this viewport width the card goes beside the point, the half of the screen without it;
/// narrower, the full width above or below it.
pub const CARD_BESIDE_FROM: f64 = 960.0;
/// The widest card beside the point, CSS px.
const CARD_WIDTH: f64 = 460.0;
/// The lowest card, CSS px (its heading and a row or two, scrolling).
const CARD_MIN_HEIGHT: f64 = 120.0;

impl CardPlacement {
    /// Whether the card covers the point (with the margin around it).
    pub fn covers(&self, (x, y): (f64, f64)) -> bool {
        let m = CARD_MARGIN / 2.0;
        (self.left - m..=self.left + self.width + m).contains(&x)
            && (self.top - m..=self.top + self.max_height + m).contains(&y)
    }
}

/// The card for a `point` (client px) in a `viewport` (width, height): beside it on wide screens,
/// staying on its side while the point keeps clear of it (`previous`), so that it does not jump
/// with every move of the mouse; on narrow screens above or below the finger, whichever leaves
/// more room, the full width (every column readable, none cut).
pub fn card_placement(
    viewport: (f64, f64),
    point: (f64, f64),
    previous: Option<CardPlacement>,
) -> CardPlacement {
    let (w, h) = viewport;
    let (x, y) = point;
    let m = CARD_MARGIN;
    if w >= CARD_BESIDE_FROM {
        let width = (w * 0.4).min(CARD_WIDTH);
        let right = w - m - width;
        let kept = previous
            .filter(|p| p.width == width && (p.left == m || p.left == right))
            .filter(|p| !(p.left - m..=p.left + p.width + m).contains(&x));
        let left = match kept {
            Some(p) => p.left,
            None if x > w / 2.0 => m,
            None => right,
        };
        return CardPlacement {
            left,
            top: m,
            width,
            max_height: (h - 2.0 * m).max(CARD_MIN_HEIGHT),
        };
    }
    let above = y - 2.0 * m;
    let below = h - y - 2.0 * m;
    let (top, max_height) = if below >= above {
        (y + m, below)
    } else {
        (m, above)
    };
    CardPlacement {
        left: m,
        top,
        width: (w - 2.0 * m).max(0.0),
        max_height: max_height.max(CARD_MIN_HEIGHT),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::runs::run_week;
    use crate::session::settings::Settings;
    use crate::widgets::chart::panels::panels;

    #[test]
    fn titles_wrap_and_cut_tick_labels_are_left_out() {
        let run = run_week(&Settings::default(), None).unwrap();
        let title = &panels(&run)[2].title;
        for (width, font) in [(390.0, 13.0), (820.0, 15.0), (1280.0, 15.0)] {
            let room = width - 16.0;
            let lines = wrap_text(title, room, font);
            assert_eq!(&lines.join(" "), title, "nothing of the title is lost");
            assert!(
                lines.iter().all(|l| text_width(l, font) <= room),
                "{width}: {lines:?}"
            );
        }
        assert!(wrap_text(title, 374.0, 13.0).len() >= 2, "a phone wraps it");
        assert_eq!(wrap_text("Outside temperature", 374.0, 13.0).len(), 1);
        assert!(wrap_text("", 100.0, 13.0).is_empty());
        // A word longer than a line keeps a line of its own.
        assert_eq!(
            wrap_text("a verylongword b", 30.0, 10.0),
            ["a", "verylongword", "b"]
        );
        // The week's last day sits at the plot's right edge: its label would be cut there.
        let width = 820.0;
        let (x0, x1) = (8.0 + Y_LABEL_AREA, width - 12.0);
        let at_day = |d: f64| x0 + d / (7.0 * 1.01) * (x1 - x0);
        assert!(!tick_fits(at_day(7.0), "Fri 15 Jan", 11.0, width));
        assert!(tick_fits(at_day(6.0), "Thu 14 Jan", 11.0, width));
        assert!(tick_fits(at_day(0.0), "Fri 8 Jan", 11.0, width));
        assert!(!tick_fits(3.0, "Fri 8 Jan", 11.0, width));
        let json = drawn_texts_json(&[DrawnText {
            text: "Mon \"4\"".into(),
            x: 12.345,
            font_px: 11.0,
            centred: true,
        }]);
        let back: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(back[0]["text"], "Mon \"4\"");
        assert_eq!(back[0]["x"], 12.3);
        assert_eq!(back[0]["centred"], true);
    }

    #[test]
    fn the_readout_card_stays_in_the_viewport_clear_of_the_point() {
        for (w, h) in [(390.0, 844.0), (820.0, 1180.0), (1280.0, 800.0)] {
            for fx in [0.02, 0.3, 0.5, 0.7, 0.98] {
                for fy in [0.05, 0.3, 0.5, 0.7, 0.95] {
                    let p = (w * fx, h * fy);
                    let c = card_placement((w, h), p, None);
                    assert!(
                        c.left >= 0.0
                            && c.top >= 0.0
                            && c.left + c.width <= w
                            && c.top + c.max_height <= h,
                        "{w}×{h} at {p:?}: {c:?}"
                    );
                    assert!(!c.covers(p), "{w}×{h} at {p:?}: {c:?}");
                    if w < CARD_BESIDE_FROM {
                        // Every column readable: the full width, above or below the finger.
                        assert_eq!(c.width, w - 2.0 * CARD_MARGIN);
                        assert!(c.max_height >= h / 2.0 - 2.0 * CARD_MARGIN - 1e-9);
                    }
                }
            }
        }
        // Beside the point, the card keeps its side while the point stays clear of it.
        let view = (1280.0, 800.0);
        let first = card_placement(view, (300.0, 400.0), None);
        assert!(first.left > 640.0, "{first:?}");
        assert_eq!(card_placement(view, (700.0, 400.0), Some(first)), first);
        let crossed = card_placement(view, (first.left + 10.0, 400.0), Some(first));
        assert_eq!(crossed.left, CARD_MARGIN);
        assert!(!crossed.covers((first.left + 10.0, 400.0)));
    }
}
