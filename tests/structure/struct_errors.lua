-- Bad structural input is refused with a message naming the problem.
local t = require("ttail.tap").new()
local inf = math.huge

local function base()
  return { "fin", from = { 0.5, 0, 0 }, to = { 0.5, 0, 6 }, elements = 4, EA = inf, GJ = 1e6,
    EI_flap = 1e7, EI_chord = inf, chord_axis = { 1, 0, 0 }, mass = 35, inertia = 8, cg = 0.2 }
end
local function with(k, v)
  local b = base()
  b[k] = v
  return b
end
local function model()
  local m = ttail.model { name = "e" }
  m:beam(base())
  m:clamp("fin.root")
  return m
end

for _, k in ipairs { "GJ", "EI_flap", "EI_chord", "EA" } do
  t:ok(pcall(function() ttail.model():beam(with(k, 0)) end), "zero " .. k .. " accepted (a mechanism unless clamped)")
  t:raises(function() ttail.model():beam(with(k, -5)) end, "m:beam: beam 'fin': '" .. k .. "' must be zero or positive",
    "negative " .. k .. " refused")
end
t:ok(pcall(function() ttail.model():beam(with("mass", 0)) end), "a massless beam is accepted (Nastran's PBAR without density)")
t:raises(function() ttail.model():beam(with("mass", -1)) end, "m:beam: beam 'fin': 'mass' must be zero or positive %(got %-1%)",
  "negative beam mass refused")
t:raises(function() ttail.model():beam(with("inertia", -1)) end, "'inertia' must be zero or positive",
  "negative inertia refused")
t:raises(function() ttail.model():beam(with("to", { 0.5, 0, 0 })) end, "zero length", "zero-length beam refused")
t:raises(function() ttail.model():beam(with("chord_axis", { 0, 0, 2 })) end, "chord_axis.*parallel",
  "chord axis along the beam refused")
t:raises(function() ttail.model():beam(with("elements", 0)) end, "m:beam: beam 'fin': 'elements' must be at least 1 %(got 0%)",
  "no elements refused")
t:raises(function() ttail.model():beam(with("EJ", 1)) end, "unknown option 'EJ'", "unknown option named")
t:raises(function() ttail.model():beam(with("GJ", nil)) end, "option 'GJ' is required", "missing stiffness named")
t:raises(function() ttail.model():beam(with(1, nil)) end, "first entry must be the beam's name", "beam name required")
t:raises(function() local m = model(); m:beam(base()) end, "m:beam: beam 'fin' already exists", "duplicate beam refused")
t:raises(function() ttail.model():beam(with(1, "a.b")) end, "must not contain '%.'", "dotted beam name refused")
t:raises(function() ttail.model():beam(with("from", "wing.tip")) end, "option 'from': unknown node 'wing.tip'",
  "beam from an unknown node")

-- nodes
t:raises(function() model():clamp("fin.9") end, "m:clamp: unknown node 'fin.9' %(beam 'fin' has nodes 0 to 4%)",
  "node index out of range named")
t:raises(function() model():clamp("wing.tip") end, "unknown node 'wing.tip'", "unknown node named")
t:raises(function() model():clamp("fin.root", "127") end, "digits 1 to 6", "bad clamp components")
t:raises(function() model():link("fin.tip", "fin.tip") end, "m:link: a node cannot be linked to itself", "self link refused")

-- masses
t:raises(function() model():mass { at = "fin.tip", mass = 0 } end, "m:mass: 'mass' must be positive %(got 0%)", "zero lumped mass")
t:raises(function() model():mass { at = "fin.tip", mass = -3 } end, "'mass' must be positive", "negative lumped mass")
t:raises(function() model():mass { at = { 3, 3, 3 }, mass = 3 } end, "no node at {3, 3, 3} %(attached to nothing%)",
  "mass attached to nothing")
t:raises(function() model():mass { at = "htp.3", mass = 3 } end, "unknown node 'htp.3'", "mass on an unknown node")
t:raises(function() model():mass { mass = 3 } end, "option 'at' is required", "mass without a node")
t:raises(function() model():mass { at = "fin.tip", mass = 1, inertia = { -1, 0, 0 } } end,
  "moments must be zero or positive", "negative moment of inertia")
t:raises(function() model():spring { at = "fin.tip", k = { 0, 0, 0, 0, 0, 0 } } end, "m:spring: every stiffness is zero",
  "empty spring")
t:raises(function() model():spring { at = "fin.tip", k = { 0, 0, -1, 0, 0, 0 } } end, "stiffness 3 must be zero or positive",
  "negative spring")
t:raises(function() model():node { "x", at = { 0.5, 0, 6 } } end, "m:node: a node already exists at {0.5, 0, 6}", "node on top of a node")

-- modes
local m = model()
t:raises(function() m:modes { n = 1000 } end, "m:modes: asked for 1000 modes but the model has only 12 degrees of freedom",
  "more modes than DOF")
t:raises(function() m:modes { n = 0 } end, "m:modes: 'n' must be at least 1 %(got 0%)", "no modes asked")
t:raises(function() m:modes { n = 2, method = "qr" } end, "option 'method' must be", "unknown solver named")
t:raises(function() m:modes { k = 2 } end, "unknown option 'k'", "unknown modes option")
t:raises(function() ttail.model():modes { n = 2 } end, "m:modes: the model has no structure", "modes of an empty model")
local nomass = ttail.model()
nomass:beam(with("inertia", 0))
nomass:clamp("fin.root")
-- A DOF with stiffness but no mass is condensed: the limit of a vanishing
-- inertia, as Nastran's massless elements.
do
  local small = ttail.model()
  small:beam(with("inertia", 1e-9))
  small:clamp("fin.root")
  local a, b = nomass:modes { n = 4 }, small:modes { n = 4 }
  for i = 1, 4 do
    t:near(a.frequency[i], b.frequency[i], 1e-9, ("massless torsion: mode %d is the limit of a vanishing inertia"):format(i))
  end
end
t:raises(function() nomass:modes { n = 12 } end, "m:modes: asked for 12 modes but the model has only 8 with mass",
  "more modes than DOF with mass")
local lone = ttail.model()
lone:node { "a", at = { 0, 0, 0 } }
lone:mass { at = "a", mass = 1 }
t:raises(function() lone:modes { n = 1 } end,
  "m:modes: node .a. rx has neither mass nor stiffness %(give the beam an inertia, add a mass or clamp it%)",
  "a DOF with neither mass nor stiffness named")
local md = m:modes { n = 3 }
t:raises(function() md:shape(4, "fin.tip") end, "mode 4 out of range 1..3", "mode index checked")
t:raises(function() md:shape(1, "fin.77") end, "unknown node 'fin.77'", "shape at an unknown node")
t:raises(function() md:shape(1, { 0, 0, 1 }, "wing") end, "unknown beam or node 'wing'", "shape on an unknown beam")
t:raises(function() md:quadratic(1, 5, "fin.tip") end, "mode 5 out of range", "quadratic index checked")
m:mass { at = "fin.tip", mass = 10 }
t:raises(function() md:shape(1, "fin.tip") end, "structure changed since these modes were computed",
  "stale modes refused")
t:done()
