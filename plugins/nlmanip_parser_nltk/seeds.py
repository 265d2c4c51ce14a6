"""The hand-chosen WordNet senses the lexicon is grown from (paper §3.2).

As in the paper, the pick-and-place group is gathered from WordNet — the synsets of the
direct-manipulation verbs and every verb below them (troponyms) — while the tool and device
groups are entered by hand. Synset names are checked against WordNet when the lexicon is built,
so a typo fails `make setup`, not a user's instruction.
"""

from __future__ import annotations

#: Direct manipulation (pick and place). Senses of pick, take, put, place, move, bring, grab, ...
PICK_AND_PLACE = (
    "take.v.04",  # get into one's hands, take physically
    "take.v.08",  # take into one's possession
    "pick_up.v.01",
    "pick_up.v.02",
    "pick.v.02",
    "catch.v.04",  # grab: take hold of so as to seize
    "snap_up.v.01",
    "grab.v.05",
    "grasp.v.01",
    "hold.v.02",
    "lift.v.02",
    "raise.v.02",
    "hoist.v.01",
    "get.v.01",
    "bring.v.04",  # fetch
    "remove.v.01",
    "put.v.01",  # put, place, set, lay, pose, position
    "lay.v.02",
    "leave.v.02",  # "leave the cup on the table"
    "add.v.01",  # "add 3 eggs to the bowl"
    "stack.v.02",
    "insert.v.01",
    "move.v.02",
    "bring.v.01",
    "transport.v.02",  # carry
    "push.v.01",
    "pull.v.01",
    "slide.v.03",
    "drop.v.01",
    "let_go_of.v.01",  # release
    "pass.v.05",  # hand
    "give.v.03",
    "throw.v.01",
    "lower.v.01",
    "turn.v.04",
    "rotate.v.04",
    "flip.v.08",
    "open.v.01",
    "close.v.01",
    "arrange.v.01",
    "collect.v.01",
)

#: Tool use: the held object is used on another (entered by hand, as the paper does).
TOOL_USE = (
    "cut.v.01",
    "slit.v.01",  # slice
    "slice.v.03",
    "chop.v.01",
    "dice.v.01",
    "carve.v.03",
    "stir.v.01",
    "stir.v.08",
    "blend.v.03",  # mix
    "whisk.v.04",
    "beat.v.10",
    "pour.v.01",
    "decant.v.01",
    "fill.v.01",
    "spread.v.01",
    "scoop.v.01",
    "skin.v.04",  # peel
    "grate.v.03",
    "squash.v.01",  # mash
    "clean.v.01",
    "clean.v.08",
    "wipe.v.01",
    "scrub.v.01",
    "wash.v.03",
    "brush.v.01",
    "sweep.v.01",
    "screw.v.02",
    "screw.v.04",
    "unscrew.v.01",
    "unscrew.v.02",
    "tighten.v.01",
    "loosen.v.01",
    "hammer.v.01",
    "saw.v.01",
    "paint.v.02",
    "write.v.07",
    "draw.v.06",
    "serve.v.06",
    "water.v.01",
)

#: Device use: a trigger, button or switch must be actuated (entered by hand). The object named
#: is the device itself: "turn on the tv", "press the button".
DEVICE_USE = (
    "switch_on.v.01",  # turn on
    "switch_off.v.01",  # turn off
    "begin.v.03",  # start: set in motion
    "start.v.08",  # get going or set in motion
    "press.v.01",
    "trip.v.04",  # trigger, activate
    "trigger.v.02",
    "activate.v.02",
    "operate.v.03",
)

#: Device use where the device acts on the object named: "spray the table", "drill the wall".
DEVICE_INSTRUMENT = (
    "spray.v.02",
    "spray.v.03",
    "bore.v.02",  # drill
    "vacuum.v.01",
    "crispen.v.01",  # toast
    "microwave.v.01",
)

#: "use X": the category comes from X (tool or device).
USE = ("use.v.01", "use.v.04", "practice.v.04")

#: Understood but not manipulation: moved to `ignored` (navigation, waiting, looking).
NAVIGATION = (
    "travel.v.01",  # go, move
    "go.v.03",
    "come.v.01",
    "arrive.v.01",
    "approach.v.01",
    "walk.v.01",
    "follow.v.01",
    "wait.v.01",
    "wait.v.02",
    "look.v.01",
    "search.v.01",
    "search.v.02",
    "find.v.03",
    "enter.v.01",
    "leave.v.01",
    "return.v.01",
    "head.v.01",
    "stop.v.01",
    "turn.v.01",
)

#: Pick-and-place senses whose trailing PP says which object is meant, not where it goes:
#: "take the phone on the couch". The other pick-and-place verbs read it as the goal.
TAKE_FRAME = (
    "take.v.04",
    "take.v.08",
    "pick_up.v.01",
    "pick_up.v.02",
    "pick.v.02",
    "catch.v.04",
    "snap_up.v.01",
    "grab.v.05",
    "grasp.v.01",
    "lift.v.02",
    "raise.v.02",
    "hoist.v.01",
    "get.v.01",
    "bring.v.04",
    "remove.v.01",
    "let_go_of.v.01",
    "open.v.01",
    "close.v.01",
)

#: Nouns by hypernym: the first artifact sense below one of these decides the kind.
DEVICE_NOUNS = (
    "power_tool.n.01",
    "electrical_device.n.01",
    "home_appliance.n.01",
    "atomizer.n.01",
    "electronic_equipment.n.01",
    "machine.n.01",
    "switch.n.01",
)
TOOL_NOUNS = (
    "edge_tool.n.01",
    "hand_tool.n.01",
    "tool.n.01",
    "utensil.n.01",
    "cutlery.n.02",
    "cleaning_implement.n.01",
    "writing_implement.n.01",
    "implement.n.01",
)
CONTAINER_NOUNS = ("container.n.01", "vessel.n.03")
#: Precedence when a sense falls below several: a drill is a tool *and* a power tool.
NOUN_KIND_ORDER = (("device", DEVICE_NOUNS), ("tool", TOOL_NOUNS), ("container", CONTAINER_NOUNS))
