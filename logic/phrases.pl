% How the confirmation page (intent serve) says a proposal to the user, as one question.
%
% phrase(Task, N, Text): the words for Task on N objects; {1} and {2} stand for the
% objects' names in the proposal's order (its focus group, the order the user pointed).
% The page writes the text with a capital and a question mark: "Pour from the bottle into
% the mug?". A task on a number of objects with no phrase here is said generically from
% its name and objects ("Insert in the bottle and the mug?"). Ours: plain words for what
% the task's fusion rules do (fusion.pl), for a listener who hears them read out.
%
% These facts are read by the page only; no rule of the reasoning uses them.

% pass: every pass sequence ends with handOver, the object brought to the user.
phrase(pass, 1, 'hand you the {1}').
phrase(use, 1, 'use the {1}').
% use(tool, furniture or container): the tool's working part on the second object.
phrase(use, 2, 'use the {1} on the {2}').
% pourOut(O): hold it and pour its content out; pourOut(O1, O2): from the first into the second.
phrase(pourOut, 1, 'pour out the {1}').
phrase(pourOut, 2, 'pour from the {1} into the {2}').
% pourIn(O): pour into it; pourIn(O1, O2): from the second into the first.
phrase(pourIn, 1, 'pour into the {1}').
phrase(pourIn, 2, 'pour from the {2} into the {1}').
phrase(grasp, 1, 'pick up the {1}').
% place(O): put it down on the robot's free place; place(O1, O2): onto the second.
phrase(place, 1, 'put the {1} down').
phrase(place, 2, 'put the {1} on the {2}').
phrase(push, 1, 'push the {1}').
phrase(press, 1, 'press the {1}').
phrase(insertIn, 1, 'insert the {1}').
% insertIn(O1, O2): the first into the second's opening.
phrase(insertIn, 2, 'put the {1} into the {2}').

% action_phrase(Action, Text), part_phrase(Part, Text) and part_phrase(Object, Part, Text):
% the words for a step's action (actions.pl) and functional part (parts.pl) when a question
% names a step — to tell two ways of a task apart ("Hand you the knife (hold the knife's
% blade)?") — a part's object's own fact first. A name with no phrase is said as it is,
% split into words ("grasp the knife's cutting part"). Ours: everyday words for the
% actions and for the parts of the objects of ontology.pl, for a listener who hears them.
action_phrase(grasp, hold).
action_phrase(placeOn, 'put down').
action_phrase(insertInTo, 'put in').
action_phrase(handOver, 'hand over').
part_phrase(holdingPart, handle).
part_phrase(poundingPart, head).
part_phrase(cuttingPart, blade).
part_phrase(scoopingPart, bowl).
part_phrase(containingPart, body).
part_phrase(buttonPart, buttons).
part_phrase(brushingPart, bristles).
part_phrase(supportingPart, top).
% objects held by what is not called a handle
part_phrase(remote, holdingPart, grip).
part_phrase(bottle, holdingPart, neck).
part_phrase(chair, supportingPart, seat).
