% Object-action (OA) affordances as CP-Logic (paper §3.2.2, Table 2; SPEC §3).
%
%   P::action(X, Action, O, Part) :- robot(X), has_part(O, Part).
%
% "Robot X can do Action on the Part of O" (the paper's cutWith(X, O, cuttingPart(O))),
% with P from the part's geometry and function. One rule per (part, action).
% Sources: "paper" = Liu et al. 2025 §3.2.2; "ours" = our choice by analogy with the
% paper's cuttingPart rules: the part's own function high (0.95 there), grasping a part
% that is not made for it low (0.3), pushing it lower still (0.1).

% holdingPart: grasp, push. ours: a handle is made to be grasped (0.95, like the
% paper's cutWith for a blade); pushing an object by its handle is plausible (0.3).
0.95::action(X, grasp, O, holdingPart) :- robot(X), has_part(O, holdingPart).
0.3::action(X, push, O, holdingPart) :- robot(X), has_part(O, holdingPart).

% poundingPart: poundWith, grasp, push. ours, as the paper's cuttingPart.
0.95::action(X, poundWith, O, poundingPart) :- robot(X), has_part(O, poundingPart).
0.3::action(X, grasp, O, poundingPart) :- robot(X), has_part(O, poundingPart).
0.1::action(X, push, O, poundingPart) :- robot(X), has_part(O, poundingPart).

% cuttingPart: cutWith, grasp, push. paper: 0.95, 0.3, 0.1.
0.95::action(X, cutWith, O, cuttingPart) :- robot(X), has_part(O, cuttingPart).
0.3::action(X, grasp, O, cuttingPart) :- robot(X), has_part(O, cuttingPart).
0.1::action(X, push, O, cuttingPart) :- robot(X), has_part(O, cuttingPart).

% scoopingPart: scoopWith, grasp, push. ours, as the paper's cuttingPart.
0.95::action(X, scoopWith, O, scoopingPart) :- robot(X), has_part(O, scoopingPart).
0.3::action(X, grasp, O, scoopingPart) :- robot(X), has_part(O, scoopingPart).
0.1::action(X, push, O, scoopingPart) :- robot(X), has_part(O, scoopingPart).

% brushingPart: brushWith, grasp, push. ours, as the paper's cuttingPart.
0.95::action(X, brushWith, O, brushingPart) :- robot(X), has_part(O, brushingPart).
0.3::action(X, grasp, O, brushingPart) :- robot(X), has_part(O, brushingPart).
0.1::action(X, push, O, brushingPart) :- robot(X), has_part(O, brushingPart).

% containingPart: pourWith, insertInTo, grasp, push. ours: pouring is what a container's
% body is for (0.9); receiving an inserted object is its second use (0.6); a cup or bowl
% without a handle is grasped by its body, so grasping is likelier (0.5) than for a blade;
% a container's body is also where one pushes it (0.3).
0.9::action(X, pourWith, O, containingPart) :- robot(X), has_part(O, containingPart).
0.6::action(X, insertInTo, O, containingPart) :- robot(X), has_part(O, containingPart).
0.5::action(X, grasp, O, containingPart) :- robot(X), has_part(O, containingPart).
0.3::action(X, push, O, containingPart) :- robot(X), has_part(O, containingPart).

% buttonPart: press, push. ours: a button is made to be pressed (0.95); a push on it is
% a weak press (0.2).
0.95::action(X, press, O, buttonPart) :- robot(X), has_part(O, buttonPart).
0.2::action(X, push, O, buttonPart) :- robot(X), has_part(O, buttonPart).

% supportingPart: placeOn, push. ours: a support surface is made to have things placed
% on it (0.95); pushing furniture (a chair to the table) is plausible but rarer (0.3).
0.95::action(X, placeOn, O, supportingPart) :- robot(X), has_part(O, supportingPart).
0.3::action(X, push, O, supportingPart) :- robot(X), has_part(O, supportingPart).
