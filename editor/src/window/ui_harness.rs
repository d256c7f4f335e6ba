//! A headless egui driver for the UI's tests: runs frames of a drawing function on a fixed
//! screen, reads back the text it painted (with where), and clicks a label the way a user
//! would — pointer moved over it, pressed in one frame, released in the next.

/// The texts of a frame: each painted text and its screen rectangle, in paint order.
pub type Texts = Vec<(String, egui::Rect)>;

/// One headless egui context and its clock.
pub struct Harness {
    ctx: egui::Context,
    size: egui::Vec2,
    time: f64,
    /// The texts of the last frame.
    pub texts: Texts,
    /// The number of shapes of the last frame.
    pub shapes: usize,
}

impl Harness {
    /// A context with a 1280×720 screen.
    pub fn new() -> Self {
        Self::with_size(1280.0, 720.0)
    }

    /// A context with a `width`×`height` screen.
    pub fn with_size(width: f32, height: f32) -> Self {
        Self {
            ctx: egui::Context::default(),
            size: egui::vec2(width, height),
            time: 0.0,
            texts: Vec::new(),
            shapes: 0,
        }
    }

    /// Runs one frame with `events`; returns the commands `draw` returned.
    pub fn frame(
        &mut self,
        events: Vec<egui::Event>,
        draw: &mut dyn FnMut(&mut egui::Ui) -> Vec<String>,
    ) -> Vec<String> {
        self.time += 0.1;
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, self.size)),
            time: Some(self.time),
            events,
            ..egui::RawInput::default()
        };
        let mut commands = Vec::new();
        let mut output = self.ctx.run_ui(input, |ui| commands.extend(draw(ui)));
        // No renderer takes the font atlas here.
        output.textures_delta.clear();
        self.shapes = output.shapes.len();
        self.texts.clear();
        for clipped in &output.shapes {
            collect_texts(&clipped.shape, &mut self.texts);
        }
        commands
    }

    /// Runs frames until windows have sized themselves (egui lays a new window out once
    /// before showing it); returns the commands of those frames.
    pub fn settle(&mut self, draw: &mut dyn FnMut(&mut egui::Ui) -> Vec<String>) -> Vec<String> {
        let mut commands = Vec::new();
        for _ in 0..3 {
            commands.extend(self.frame(Vec::new(), draw));
        }
        commands
    }

    /// Whether the last frame painted `text` exactly.
    pub fn shows(&self, text: &str) -> bool {
        self.texts.iter().any(|(t, _)| t == text)
    }

    /// Clicks the `nth` (from 0) text of the last frame that reads exactly `text`, then lets
    /// the UI settle; returns the commands of those frames. Panics (a test failure) when the
    /// text is not on screen.
    pub fn click(
        &mut self,
        text: &str,
        nth: usize,
        draw: &mut dyn FnMut(&mut egui::Ui) -> Vec<String>,
    ) -> Vec<String> {
        let Some(&(_, rect)) = self.texts.iter().filter(|(t, _)| t == text).nth(nth) else {
            let shown: Vec<&str> = self.texts.iter().map(|(t, _)| t.as_str()).collect();
            panic!("no {nth}th {text:?} on screen; shown: {shown:?}");
        };
        let pos = rect.center();
        let button = |pressed| egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        };
        let mut commands = self.frame(vec![egui::Event::PointerMoved(pos)], draw);
        commands.extend(self.frame(vec![button(true)], draw));
        commands.extend(self.frame(vec![button(false)], draw));
        commands.extend(self.settle(draw));
        commands
    }
}

/// Appends the texts of `shape` (and of the shapes it holds).
fn collect_texts(shape: &egui::Shape, texts: &mut Texts) {
    match shape {
        egui::Shape::Vec(shapes) => {
            for s in shapes {
                collect_texts(s, texts);
            }
        }
        egui::Shape::Text(t) => {
            let rect = t.galley.rect.translate(t.pos.to_vec2());
            texts.push((t.galley.text().to_owned(), rect));
        }
        _ => {}
    }
}
