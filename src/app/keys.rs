//! The keyboard: which press is which command. Every press is one command,
//! in the order pressed, however many arrive between two repaints (egui's
//! `consume_key` takes all presses of a key as one, which lost steps).

use super::state::Command;
use eframe::egui::{Event, Key, Modifiers};

/// A key with its modifiers, and the command it gives.
type Binding = (Modifiers, Key, fn() -> Command);

/// The keys, most specific first: Ctrl+Shift+Z is checked before Ctrl+Z.
const KEYS: &[Binding] = &[
    (Modifiers::NONE, Key::Space, || Command::TogglePlay),
    (Modifiers::NONE, Key::ArrowRight, || Command::Forward),
    (Modifiers::NONE, Key::ArrowLeft, || Command::Back),
    (Modifiers::NONE, Key::Home, || Command::First),
    (Modifiers::NONE, Key::End, || Command::Last),
    (Modifiers::NONE, Key::Plus, || Command::Faster),
    (Modifiers::NONE, Key::Equals, || Command::Faster),
    (Modifiers::NONE, Key::Minus, || Command::Slower),
    (Modifiers::NONE, Key::PageDown, || Command::NextEvent),
    (Modifiers::NONE, Key::PageUp, || Command::PrevEvent),
    (
        Modifiers {
            shift: true,
            ..Modifiers::COMMAND
        },
        Key::Z,
        || Command::Redo,
    ),
    (Modifiers::COMMAND, Key::Y, || Command::Redo),
    (Modifiers::COMMAND, Key::Z, || Command::Undo),
];

fn command_of(key: Key, mods: Modifiers) -> Option<Command> {
    KEYS.iter().find_map(|&(pattern, k, cmd)| {
        // Plain keys take no Ctrl or Alt; Shift is allowed (for `+`).
        let plain_ok = pattern.command || (!mods.command && !mods.ctrl && !mods.alt && !mods.mac_cmd);
        (k == key && plain_ok && mods.matches_logically(pattern)).then(cmd)
    })
}

/// The commands of the key presses among `events`, one per press, in order.
/// Those events are taken out; every other event stays.
pub fn take_commands(events: &mut Vec<Event>) -> Vec<Command> {
    let mut out = Vec::new();
    events.retain(|e| match e {
        Event::Key {
            key,
            modifiers,
            pressed: true,
            ..
        } => match command_of(*key, *modifiers) {
            Some(c) => {
                out.push(c);
                false
            }
            None => true,
        },
        _ => true,
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn press(key: Key, modifiers: Modifiers) -> Event {
        Event::Key {
            key,
            physical_key: None,
            pressed: true,
            repeat: false,
            modifiers,
        }
    }

    fn names(c: &[Command]) -> Vec<String> {
        c.iter().map(|c| format!("{c:?}")).collect()
    }

    #[test]
    fn every_press_is_one_command_in_order() {
        // 40 presses between two repaints: 40 steps.
        let mut ev: Vec<Event> = (0..40).map(|_| press(Key::ArrowRight, Modifiers::NONE)).collect();
        let got = take_commands(&mut ev);
        assert_eq!(got.len(), 40);
        assert!(got.iter().all(|c| matches!(c, Command::Forward)));
        assert!(ev.is_empty());
        // Interleaved keys keep their order; releases and text stay.
        let mut ev = vec![
            press(Key::ArrowRight, Modifiers::NONE),
            press(Key::ArrowLeft, Modifiers::NONE),
            Event::Text("x".into()),
            press(Key::ArrowRight, Modifiers::NONE),
            Event::Key {
                key: Key::ArrowRight,
                physical_key: None,
                pressed: false,
                repeat: false,
                modifiers: Modifiers::NONE,
            },
        ];
        assert_eq!(names(&take_commands(&mut ev)), ["Forward", "Back", "Forward"]);
        assert_eq!(ev.len(), 2);
    }

    #[test]
    fn undo_redo_and_modifiers() {
        let shift_cmd = Modifiers {
            shift: true,
            ..Modifiers::COMMAND
        };
        let mut ev = vec![
            press(Key::Z, Modifiers::COMMAND),
            press(Key::Z, shift_cmd),
            press(Key::Y, Modifiers::COMMAND),
            press(Key::Equals, Modifiers::SHIFT),
            // Ctrl+Right is not a step, and plain Z is not undo.
            press(Key::ArrowRight, Modifiers::COMMAND),
            press(Key::Z, Modifiers::NONE),
        ];
        assert_eq!(names(&take_commands(&mut ev)), ["Undo", "Redo", "Redo", "Faster"]);
        assert_eq!(ev.len(), 2);
    }
}
