# The Test Action Bank of the Test Action Bank thesis (chapter 4).
#
# categories: Figure 4.13 (TaskID, TaskNm, verb) plus the prefix of the task indices of
#   each tree (Figures 4.14-4.17: 2.1 support, 2.2 pass, 2.3 move, 2.4 feed).
# trees: Figures 4.2-4.5 as nested children, in the thesis's left-to-right order; idx, lft
#   and rgt are the values printed in Figures 4.14-4.17. The loader builds lft/rgt from the
#   nesting and refuses the file when they differ from the printed ones.
# clues: the words that locate a task (section 4.3.1: "find a word as a task's clue").
#   A clue of several words ("hot drink") matches only when every word is among the
#   command's clues, so "a drink" stays at drink and "a hot drink" goes one level down.
#   A task with no clues is reached only through its descendants.
# test_actions: Figure 4.18 (id, TA name, user intention, test action, TaskIdx). The figure
#   numbers them 1..20 (20 rows).
# Names follow the figures; where two figures differ the database figure (4.14-4.17) wins,
#   except 2.2.20: Figure 4.14 prints "burger", the running TAB of Figure 4.22 prints
#   "hamburger"; the name here is "hamburger" and both words are clues.

categories:
  - {id: 1, name: move object, verb: move, index_prefix: "2.3"}
  - {id: 2, name: pass object, verb: pass, index_prefix: "2.2"}
  - {id: 3, name: feed food, verb: feed, index_prefix: "2.4"}
  - {id: 4, name: support by arm, verb: support, index_prefix: "2.1"}

trees:
  pass:
    {idx: 2.2.1, name: Pass an object, lft: 1, rgt: 44, clues: [], children: [
      {idx: 2.2.2, name: drink, lft: 2, rgt: 15, clues: [drink], children: [
        {idx: 2.2.5, name: Hot drink, lft: 3, rgt: 8, clues: [hot drink], children: [
          {idx: 2.2.11, name: coffee, lft: 4, rgt: 5, clues: [coffee]},
          {idx: 2.2.12, name: tea, lft: 6, rgt: 7, clues: [tea]}]},
        {idx: 2.2.6, name: Not hot drink, lft: 9, rgt: 14, clues: [cold drink, not hot drink], children: [
          {idx: 2.2.13, name: beer, lft: 10, rgt: 11, clues: [beer]},
          {idx: 2.2.14, name: water, lft: 12, rgt: 13, clues: [water]}]}]},
      {idx: 2.2.3, name: food, lft: 16, rgt: 37, clues: [food], children: [
        {idx: 2.2.7, name: dishes, lft: 17, rgt: 30, clues: [dish], children: [
          {idx: 2.2.15, name: Hot food, lft: 18, rgt: 23, clues: [hot food], children: [
            {idx: 2.2.19, name: pizza, lft: 19, rgt: 20, clues: [pizza]},
            {idx: 2.2.20, name: hamburger, lft: 21, rgt: 22, clues: [hamburger, burger]}]},
          {idx: 2.2.16, name: Not hot food, lft: 24, rgt: 29, clues: [cold food, not hot food], children: [
            {idx: 2.2.21, name: salad, lft: 25, rgt: 26, clues: [salad]},
            {idx: 2.2.22, name: ketchup, lft: 27, rgt: 28, clues: [ketchup]}]}]},
        {idx: 2.2.8, name: packed, lft: 31, rgt: 36, clues: [packed food], children: [
          {idx: 2.2.17, name: Muffin, lft: 32, rgt: 33, clues: [muffin]},
          {idx: 2.2.18, name: bread, lft: 34, rgt: 35, clues: [bread]}]}]},
      {idx: 2.2.4, name: fruit, lft: 38, rgt: 43, clues: [fruit], children: [
        {idx: 2.2.9, name: apple, lft: 39, rgt: 40, clues: [apple]},
        {idx: 2.2.10, name: banana, lft: 41, rgt: 42, clues: [banana]}]}]}
  support:
    {idx: 2.1.1, name: support by arm, lft: 1, rgt: 26, clues: [], children: [
      {idx: 2.1.2, name: sit/stand, lft: 2, rgt: 7, clues: [], children: [
        {idx: 2.1.4, name: sit down, lft: 3, rgt: 4, clues: [down]},
        {idx: 2.1.5, name: Stand up, lft: 5, rgt: 6, clues: [up]}]},
      {idx: 2.1.3, name: walk, lft: 8, rgt: 25, clues: [walk], children: [
        {idx: 2.1.6, name: On the stairs, lft: 9, rgt: 14, clues: [stairs], children: [
          {idx: 2.1.8, name: upstairs, lft: 10, rgt: 11, clues: [upstairs]},
          {idx: 2.1.9, name: downstairs, lft: 12, rgt: 13, clues: [downstairs]}]},
        {idx: 2.1.7, name: On the same level, lft: 15, rgt: 24, clues: [same level], children: [
          {idx: 2.1.10, name: Left, lft: 16, rgt: 17, clues: [left]},
          {idx: 2.1.11, name: Right, lft: 18, rgt: 19, clues: [right]},
          {idx: 2.1.12, name: Forward, lft: 20, rgt: 21, clues: [forward]},
          {idx: 2.1.13, name: Backward, lft: 22, rgt: 23, clues: [backward]}]}]}]}
  move:
    {idx: 2.3.1, name: Move an object, lft: 1, rgt: 16, clues: [], children: [
      {idx: 2.3.2, name: Keep balance, lft: 2, rgt: 7, clues: [balance], children: [
        {idx: 2.3.4, name: A bucket of water, lft: 3, rgt: 4, clues: [bucket, bucket water]},
        {idx: 2.3.5, name: fridge, lft: 5, rgt: 6, clues: [fridge]}]},
      {idx: 2.3.3, name: Needn't keep balance, lft: 8, rgt: 15, clues: [], children: [
        {idx: 2.3.6, name: TV, lft: 9, rgt: 10, clues: [tv, television]},
        {idx: 2.3.7, name: Bed, lft: 11, rgt: 12, clues: [bed]},
        {idx: 2.3.8, name: table, lft: 13, rgt: 14, clues: [table]}]}]}
  feed:
    {idx: 2.4.1, name: Feed user, lft: 1, rgt: 14, clues: [], children: [
      {idx: 2.4.2, name: Solid food, lft: 2, rgt: 7, clues: [solid food], children: [
        {idx: 2.4.4, name: Pizza, lft: 3, rgt: 4, clues: [pizza]},
        {idx: 2.4.5, name: Rice, lft: 5, rgt: 6, clues: [rice]}]},
      {idx: 2.4.3, name: Liquid, lft: 8, rgt: 13, clues: [liquid], children: [
        {idx: 2.4.6, name: Water, lft: 9, rgt: 10, clues: [water]},
        {idx: 2.4.7, name: soup, lft: 11, rgt: 12, clues: [soup]}]}]}

test_actions:
  - {id: 1, name: Walk forward, intention: Walk forward, action: Forward a bit, tasks: [2.1.1, 2.1.3, 2.1.7]}
  - {id: 2, name: Walk backward, intention: Walk backward, action: Back a bit, tasks: [2.1.1, 2.1.3, 2.1.7]}
  - {id: 3, name: Turn right, intention: Turn right, action: Turn right a little, tasks: [2.1.1, 2.1.3, 2.1.7]}
  - {id: 4, name: Turn left, intention: Turn left, action: Turn left a little, tasks: [2.1.1, 2.1.3, 2.1.7]}
  - {id: 5, name: Walk upstairs, intention: Walk upstairs, action: "Support the user walk up, then walk up", tasks: [2.1.1, 2.1.3, 2.1.6]}
  - {id: 6, name: Walk downstairs, intention: Walk downstairs, action: Walk down first then support the user walk down, tasks: [2.1.1, 2.1.3, 2.1.6]}
  - {id: 7, name: Support stand up, intention: Stand up, action: Hold the user's arm and help him stand up, tasks: [2.1.1, 2.1.2]}
  - {id: 8, name: Support sit down, intention: Sit down, action: Hold the user's arm and help him sit down, tasks: [2.1.1, 2.1.2]}
  - {id: 9, name: Take up, intention: Hold firmly, action: Take up, tasks: [2.2.1, 2.2.5, 2.2.15]}
  - {id: 10, name: Take back, intention: Hold firmly, action: Take back a bit, tasks: [2.2.1, 2.2.5, 2.2.6, 2.2.15, 2.2.16]}
  - {id: 11, name: Put down, intention: Ready to hold, action: Put down bit by bit, tasks: [2.2.1, 2.2.4, 2.2.5, 2.2.6, 2.2.8, 2.2.15, 2.2.16]}
  - {id: 12, name: Release, intention: Ready to hold, action: Release a bit, tasks: [2.2.1, 2.2.4, 2.2.5, 2.2.6, 2.2.8, 2.2.15, 2.2.16]}
  - {id: 13, name: Move up, intention: Move up, action: Move up, tasks: [2.3.3]}
  - {id: 14, name: Move down, intention: Move down, action: Move down a bit, tasks: [2.3.3]}
  - {id: 15, name: Move left, intention: Left, action: Move left a bit, tasks: [2.3.1, 2.3.2, 2.3.3]}
  - {id: 16, name: Move right, intention: Right, action: Move right a bit, tasks: [2.3.1, 2.3.2, 2.3.3]}
  - {id: 17, name: Move forward, intention: Forward, action: Move forward a bit, tasks: [2.3.1, 2.3.2, 2.3.3]}
  - {id: 18, name: Move backward, intention: Backward, action: Move backward a bit, tasks: [2.3.1, 2.3.2, 2.3.3]}
  - {id: 19, name: Stay still, intention: Stay still, action: Stay still a bit, tasks: [2.3.1, 2.3.2, 2.3.3]}
  - {id: 20, name: Move near user's mouth, intention: Need more, action: Move near user's mouth, tasks: [2.4.1]}
