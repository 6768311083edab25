% Functional parts (paper §3.2.1; SPEC §2) and the default parts of each object.
%
% part_name(P): the eight functional parts the segmentation network detects.
part_name(holdingPart).
part_name(poundingPart).
part_name(cuttingPart).
part_name(scoopingPart).
part_name(containingPart).
part_name(buttonPart).
part_name(brushingPart).
part_name(supportingPart).

% default_part(Object, Part): the parts a scene object has when the scene does not
% list them (SPEC §8: "parts may be omitted").
default_part(chair, supportingPart).
default_part(table, supportingPart).
default_part(remote, holdingPart).
default_part(remote, buttonPart).
default_part(switch, buttonPart).
default_part(cup, containingPart).
default_part(bowl, containingPart).
default_part(mug, holdingPart).
default_part(mug, containingPart).
default_part(bottle, holdingPart).
default_part(bottle, containingPart).
default_part(can, containingPart).
default_part(knife, holdingPart).
default_part(knife, cuttingPart).
default_part(scoop, holdingPart).
default_part(scoop, scoopingPart).
default_part(toothbrush, holdingPart).
default_part(toothbrush, brushingPart).
default_part(hammer, holdingPart).
default_part(hammer, poundingPart).

% has_part(O, P) facts come from the scene (the parts perception saw on O). This clause
% never succeeds; it only defines the predicate, so that a scene in which no part was
% seen still answers (with no part-based candidates) instead of raising "no clauses".
has_part(_, _) :- fail.
