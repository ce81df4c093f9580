# Word lists of the world generator (sim/generate): furniture names and the parts of
# class names a generated scene declares under Food. Ids are a word, optionally with a
# suffix (till_3, checkout_a, front_desk); the shipped scenes' ids are never drawn.
home: [till, checkout, front_desk, cash_desk, service_point, pickup_point, register, sales_desk]
display: [aisle_shelf, gondola, rack, endcap, display_stand, shop_shelf, wall_shelf, promo_shelf]
storage: [backroom_rack, stock_shelf, reserve_rack, store_room_shelf, depot_rack, stock_rack]
table: [work_table, bench, desk, sorting_table, packing_table]
basket: [tray, crate, tote, bin, hamper]
suffixes: ["", "a", "b", "c", "2", "3", "4", "5", "7", "9"]
class_stems: [Yogurt, Pickle, Honey, Jam, Oat, Rice, Tofu, Salsa, Pesto, Hummus, Kimchi, Granola]
class_tails: [Jar, Pack, Cup, Tub, Pot, Carton, Pouch]
