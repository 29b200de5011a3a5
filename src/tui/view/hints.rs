//! The hint bar: the keys worth knowing now (in a tour, while a step runs, while paused), with
//! `? help` and `q quit` always at its right end. Keys are looked up in the keymap, so a
//! rebinding shows.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use crate::tui::app::{App, Glass};

/// One hint: (key, what it does).
pub(super) type Hint = (String, &'static str);

/// The hints, most useful first, and the tail that always stays at the right end.
pub fn hints(app: &App) -> (Vec<Hint>, Vec<Hint>) {
    let k = |name: &str| app.keymap().key_of(name);
    let tail = vec![(k("help"), "help"), (k("quit"), "quit")];
    if app.question().is_some() {
        return (
            vec![("y".into(), "yes"), ("n".into(), "no")],
            vec![(k("quit-now"), "quit now")],
        );
    }
    if app.help().is_open() {
        return (
            vec![
                ("↑↓".into(), "scroll"),
                ("pgup pgdn".into(), "page"),
                (k("cancel"), "close"),
            ],
            vec![(k("quit"), "quit")],
        );
    }
    if app.picker().is_some() {
        return (
            vec![
                ("↑↓".into(), "choose"),
                ("enter".into(), "open"),
                (k("cancel"), "close"),
            ],
            vec![(k("quit"), "quit")],
        );
    }
    if app.prompt().is_some() {
        return (
            vec![
                ("enter".into(), "set"),
                (k("cancel"), "cancel"),
                ("backspace".into(), "delete"),
            ],
            vec![(k("quit-now"), "quit now")],
        );
    }
    if app.jobs().rebuild().is_some() {
        return (vec![(k("cancel"), "stop")], tail);
    }
    if app.session().busy() || app.compare().parked_busy() {
        let mut v = vec![(k("cancel"), "cancel the step")];
        if app.play().playing() {
            v.push((k("play"), "pause"));
        }
        v.push((k("next-field"), "field"));
        v.push((k("next-view"), "panel"));
        return (v, tail);
    }
    let mut v = Vec::new();
    if app.sweep().running() && !app.play().playing() {
        v.push((k("cancel"), "stop the sweep"));
    }
    if let Some(g) = app.compare().focus() {
        // Compare mode: the tour waits; the keys of the two glasses first.
        v.extend([
            (
                k("compare-focus"),
                if g == Glass::A { "drive B" } else { "drive A" },
            ),
            (
                k("lockstep"),
                if app.compare().lockstep() {
                    "lockstep off"
                } else {
                    "lockstep"
                },
            ),
            (k("compare"), "leave"),
            (k("cycle"), "cycle"),
            (k("until-limit-cycle"), "train"),
            (k("readout"), "read-out"),
            (k("jump"), "jump"),
            (k("amplitude"), "ε_T"),
            (k("avalanche"), "avalanche"),
            (k("save"), "save both"),
        ]);
        return (v, tail);
    }
    if let Some(t) = app.tour() {
        if app.detoured() {
            v.push((k("tour-next"), "back to the tour"));
        } else if t.finished() {
            v.push((k("rewind"), "restart the tour"));
            v.push((k("open"), "scenarios"));
        } else {
            v.push((k("tour-next"), "next step"));
            v.push((
                k("play"),
                if app.play().playing() {
                    "pause"
                } else {
                    "play the tour"
                },
            ));
            v.push((k("tour-back"), "step back"));
            v.push((k("rewind"), "restart"));
            v.push((k("open"), "scenarios"));
            v.push((k("next-field"), "field"));
            v.push((k("next-view"), "panel"));
            v.push((k("present"), "present"));
            return (v, tail);
        }
    }
    v.extend([
        (k("avalanche"), "avalanche"),
        (k("cycle"), "cycle"),
        (k("until-limit-cycle"), "train"),
        (k("readout"), "read-out"),
        (
            k("play"),
            if app.play().playing() {
                "pause"
            } else {
                "play"
            },
        ),
        // Short enough that `E sweep` stays at 80 columns.
        (k("sweep"), "sweep"),
        (k("step-back"), "back"),
        (k("next-field"), "field"),
        (k("compare"), "compare"),
        (k("next-view"), "panel"),
        (k("present"), "present"),
        (k("export"), "export"),
        (k("save"), "save"),
        (k("open"), "scenarios"),
        (
            format!("{} {} {}", k("seed"), k("size"), k("preparation")),
            "new sample",
        ),
    ]);
    (v, tail)
}

fn width(v: &[(String, &str)]) -> usize {
    v.iter()
        .map(|(k, d)| k.chars().count() + 1 + d.chars().count() + 2)
        .sum()
}

pub(super) fn draw(app: &App, area: Rect, buf: &mut Buffer) {
    let (mut head, tail) = hints(app);
    let room = area.width as usize;
    let tail_w = width(&tail);
    while !head.is_empty() && width(&head) + tail_w > room {
        head.pop();
    }
    let key = app.theme().key();
    let spans = |v: &[(String, &str)]| {
        let mut s = Vec::new();
        for (k, d) in v {
            s.push(Span::styled(k.clone(), key));
            s.push(Span::raw(format!(" {d}  ")));
        }
        s
    };
    Line::from(spans(&head)).render(area, buf);
    if tail_w <= room {
        let x = area.x + (room - tail_w) as u16;
        Line::from(spans(&tail)).render(Rect::new(x, area.y, tail_w as u16, 1), buf);
    }
}
