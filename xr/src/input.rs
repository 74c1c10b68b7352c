//! The controllers: one action set for both hands, suggested bindings for the common
//! controllers, and reading it into [`Hand`]s at the predicted display time.

use std::time::Duration;

use embody_robot::{Hand, Side};

use crate::convert::pose_from_xr;
use crate::error::{XrError, runtime};

/// A vibration of one controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HapticPulse {
    /// How long it lasts.
    pub duration: Duration,
    /// Strength, 0 to 1.
    pub amplitude: f32,
    /// Frequency, Hz; `None` lets the runtime choose.
    pub frequency_hz: Option<f32>,
}

impl HapticPulse {
    /// The short buzz for a target the arm cannot reach or that the workspace box moved: 40 ms
    /// at half strength, felt without being mistaken for a collision.
    pub const TARGET_LIMITED: Self = Self {
        duration: Duration::from_millis(40),
        amplitude: 0.5,
        frequency_hz: None,
    };
}

/// The actions; `hands` are the subaction paths `/user/hand/left` and `/user/hand/right`.
pub(crate) struct Controls {
    set: openxr::ActionSet,
    grip_pose: openxr::Action<openxr::Posef>,
    grip: openxr::Action<f32>,
    trigger: openxr::Action<f32>,
    click: openxr::Action<bool>,
    menu: openxr::Action<bool>,
    toggle_hud: openxr::Action<bool>,
    haptic: openxr::Action<openxr::Haptic>,
    hands: [openxr::Path; 2],
    suggested: Vec<&'static str>,
}

/// One controller this frame, with the HUD toggle that the teleop mapping does not take.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct HandReading {
    pub(crate) hand: Option<Hand>,
    pub(crate) toggle_hud: bool,
}

/// Per interaction profile, the component paths (under `/user/hand/<side>/`) of grip, trigger,
/// click, menu and the HUD toggle, per hand `[left, right]`; `None` where the controller has
/// nothing fit. Menu-like buttons that the runtime reserves (`system`) are never bound.
struct ProfileBindings {
    profile: &'static str,
    grip: &'static str,
    trigger: &'static str,
    click: Option<&'static str>,
    menu: [Option<&'static str>; 2],
    toggle_hud: [Option<&'static str>; 2],
}

const PROFILES: [ProfileBindings; 4] = [
    // The thesis's controller: squeeze is a button (read as 0 or 1), the trackpad clicks.
    ProfileBindings {
        profile: "/interaction_profiles/htc/vive_controller",
        grip: "input/squeeze/click",
        trigger: "input/trigger/value",
        click: Some("input/trackpad/click"),
        menu: [Some("input/menu/click"), Some("input/menu/click")],
        toggle_hud: [None, None],
    },
    ProfileBindings {
        profile: "/interaction_profiles/valve/index_controller",
        grip: "input/squeeze/value",
        trigger: "input/trigger/value",
        click: Some("input/thumbstick/click"),
        menu: [Some("input/b/click"), Some("input/b/click")],
        toggle_hud: [Some("input/a/click"), Some("input/a/click")],
    },
    // Only the left Touch has a menu button; the right one's B stands in.
    ProfileBindings {
        profile: "/interaction_profiles/oculus/touch_controller",
        grip: "input/squeeze/value",
        trigger: "input/trigger/value",
        click: Some("input/thumbstick/click"),
        menu: [Some("input/menu/click"), Some("input/b/click")],
        toggle_hud: [Some("input/x/click"), Some("input/a/click")],
    },
    // Select and menu only: select drives the gripper; there is no grip to stream with.
    ProfileBindings {
        profile: "/interaction_profiles/khr/simple_controller",
        grip: "",
        trigger: "input/select/click",
        click: None,
        menu: [Some("input/menu/click"), Some("input/menu/click")],
        toggle_hud: [None, None],
    },
];

impl Controls {
    /// Creates the action set and suggests every profile's bindings.
    pub(crate) fn new(instance: &openxr::Instance) -> Result<Self, XrError> {
        let path = |p: &str| {
            instance
                .string_to_path(p)
                .map_err(runtime("xrStringToPath"))
        };
        let hands = [path("/user/hand/left")?, path("/user/hand/right")?];
        let set = instance
            .create_action_set("embody", "Embody teleoperation", 0)
            .map_err(runtime("xrCreateActionSet"))?;
        let create = "xrCreateAction";
        let mut controls = Self {
            grip_pose: set
                .create_action("grip_pose", "Hand pose", &hands)
                .map_err(runtime(create))?,
            grip: set
                .create_action("grip", "Grip (toggles streaming)", &hands)
                .map_err(runtime(create))?,
            trigger: set
                .create_action("trigger", "Trigger (closes the gripper)", &hands)
                .map_err(runtime(create))?,
            click: set
                .create_action("click", "Pad click (fixes the orientation)", &hands)
                .map_err(runtime(create))?,
            menu: set
                .create_action("menu", "Menu (calibrates)", &hands)
                .map_err(runtime(create))?,
            toggle_hud: set
                .create_action("toggle_hud", "Show or hide the status", &hands)
                .map_err(runtime(create))?,
            haptic: set
                .create_action("haptic", "Vibration", &hands)
                .map_err(runtime(create))?,
            set,
            hands,
            suggested: Vec::new(),
        };
        for profile in &PROFILES {
            if controls.suggest(instance, profile)? {
                controls.suggested.push(profile.profile);
            }
        }
        Ok(controls)
    }

    /// The interaction profiles whose bindings the runtime took.
    pub(crate) fn suggested_profiles(&self) -> &[&'static str] {
        &self.suggested
    }

    /// Suggests one profile's bindings; `Ok(false)` when the runtime does not know it.
    fn suggest(&self, instance: &openxr::Instance, p: &ProfileBindings) -> Result<bool, XrError> {
        let path = |p: &str| {
            instance
                .string_to_path(p)
                .map_err(runtime("xrStringToPath"))
        };
        let mut bindings = Vec::new();
        for (i, side) in ["left", "right"].into_iter().enumerate() {
            let at = |component: &str| path(&format!("/user/hand/{side}/{component}"));
            bindings.push(openxr::Binding::new(
                &self.grip_pose,
                at("input/grip/pose")?,
            ));
            bindings.push(openxr::Binding::new(&self.haptic, at("output/haptic")?));
            if !p.grip.is_empty() {
                bindings.push(openxr::Binding::new(&self.grip, at(p.grip)?));
            }
            bindings.push(openxr::Binding::new(&self.trigger, at(p.trigger)?));
            if let Some(click) = p.click {
                bindings.push(openxr::Binding::new(&self.click, at(click)?));
            }
            if let Some(menu) = p.menu[i] {
                bindings.push(openxr::Binding::new(&self.menu, at(menu)?));
            }
            if let Some(toggle) = p.toggle_hud[i] {
                bindings.push(openxr::Binding::new(&self.toggle_hud, at(toggle)?));
            }
        }
        match instance.suggest_interaction_profile_bindings(path(p.profile)?, &bindings) {
            Ok(()) => Ok(true),
            // A runtime that does not know a profile (or a path of it) still serves the others.
            Err(
                e @ (openxr::sys::Result::ERROR_PATH_UNSUPPORTED
                | openxr::sys::Result::ERROR_PATH_INVALID),
            ) => {
                tracing::warn!(profile = p.profile, "bindings not suggested: {e}");
                Ok(false)
            }
            Err(e) => Err(runtime("xrSuggestInteractionProfileBindings")(e)),
        }
    }

    /// Attaches the action set and makes one grip space per hand.
    pub(crate) fn attach<G: openxr::Graphics>(
        &self,
        session: &openxr::Session<G>,
    ) -> Result<[openxr::Space; 2], XrError> {
        session
            .attach_action_sets(&[&self.set])
            .map_err(runtime("xrAttachSessionActionSets"))?;
        let space = |hand| {
            self.grip_pose
                .create_space(session, hand, openxr::Posef::IDENTITY)
                .map_err(runtime("xrCreateActionSpace"))
        };
        Ok([space(self.hands[0])?, space(self.hands[1])?])
    }

    /// Syncs the actions (call only while FOCUSED) and reads both hands; a hand whose pose is
    /// not valid at `time` in `base` is `None`.
    pub(crate) fn read<G: openxr::Graphics>(
        &self,
        session: &openxr::Session<G>,
        spaces: &[openxr::Space; 2],
        base: &openxr::Space,
        time: openxr::Time,
    ) -> Result<[HandReading; 2], XrError> {
        session
            .sync_actions(&[openxr::ActiveActionSet::new(&self.set)])
            .map_err(runtime("xrSyncActions"))?;
        let mut out = [HandReading {
            hand: None,
            toggle_hud: false,
        }; 2];
        for (i, reading) in out.iter_mut().enumerate() {
            let hand = self.hands[i];
            let state = "xrGetActionState";
            reading.toggle_hud = self
                .toggle_hud
                .state(session, hand)
                .map_err(runtime(state))?
                .current_state;
            let location = spaces[i]
                .locate(base, time)
                .map_err(runtime("xrLocateSpace"))?;
            let valid = openxr::SpaceLocationFlags::POSITION_VALID
                | openxr::SpaceLocationFlags::ORIENTATION_VALID;
            if !location.location_flags.contains(valid) {
                continue;
            }
            let Some(pose) = pose_from_xr(&location.pose) else {
                continue;
            };
            reading.hand = Some(Hand {
                pose,
                grip: self
                    .grip
                    .state(session, hand)
                    .map_err(runtime(state))?
                    .current_state,
                trigger: self
                    .trigger
                    .state(session, hand)
                    .map_err(runtime(state))?
                    .current_state,
                touchpad: self
                    .click
                    .state(session, hand)
                    .map_err(runtime(state))?
                    .current_state,
                menu: self
                    .menu
                    .state(session, hand)
                    .map_err(runtime(state))?
                    .current_state,
            });
        }
        Ok(out)
    }

    /// Vibrates the controller of `side`.
    pub(crate) fn pulse<G: openxr::Graphics>(
        &self,
        session: &openxr::Session<G>,
        side: Side,
        pulse: &HapticPulse,
    ) -> Result<(), XrError> {
        let nanos = i64::try_from(pulse.duration.as_nanos()).unwrap_or(i64::MAX);
        let vibration = openxr::HapticVibration::new()
            .amplitude(pulse.amplitude.clamp(0.0, 1.0))
            .frequency(pulse.frequency_hz.unwrap_or(0.0))
            .duration(openxr::Duration::from_nanos(nanos));
        self.haptic
            .apply_feedback(session, self.hands[side as usize], &vibration)
            .map_err(runtime("xrApplyHapticFeedback"))
    }
}
