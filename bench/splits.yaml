# Train / validation / test split of a world suite by building (issue 25;
# docs/tuning.md, coexplore.evaluation.splits). Generated; do not edit by hand.
# Written by: coexplore split --suite docs/results/floorplans/manifest.csv --seed 25 --out bench/splits.yaml
# Worlds: 60 train, 20 validation, 20 test; final test (never searched): 9.
seed: 25
fractions:
  train: 0.6
  validation: 0.2
  test: 0.2
suite: docs/results/floorplans/manifest.csv
suite_sha256: 97800cbaf1a3e275231da2918c31ceb63b5fbf7dec01130ca2a449d5497c7984
final_test:
  shipped:
  - maze
  - office
  - open
  real_maps:
  - aws_bookstore
  - aws_small-house
  - lse_arena
  - tb3_world
  - willow05
  - willow10
worlds:
  he_00922f91:
    building: 00922f91aa09dbdda3a74489ea0e21eb
    split: train
    png_sha256: 22eaa72746ba3f9400fa5fcdbafb95b154d7a34161f802571fe7a17be0c70c48
  he_06a0e96d:
    building: 06a0e96d04560015cb2062975f94cac4
    split: train
    png_sha256: 7c45af4d4dbc5833b58a7d46df5b1902016e6c46efb64288ded2372834f02a6b
  he_06bc4317:
    building: 06bc431757c382d508e2559e868c05c6
    split: validation
    png_sha256: 8b427c470ebb4f5b28951aefa3f42547811951952de96101777beeb1f44fff23
  he_0786ca70:
    building: 0786ca702c85e1ad37ff4b33a60a2d20
    split: train
    png_sha256: 84c24770e16a8b401cf4b937380a202c8bd23f4597ed7ed5e5fdc8f912d265cd
  he_08d4ecc4:
    building: 08d4ecc49835d0bd677138765d90a035
    split: train
    png_sha256: f98d0d0aa61fd35d0736a183b2e477110ac36dfe8594082b2fbf261a5549a234
  he_15ded3a1:
    building: 15ded3a168cd9513b876ab36600b5650
    split: validation
    png_sha256: 88ce5d6e743c5124bc48806937bad40ab3ce2ed175688d15cac9f29a668db668
  he_1605d751:
    building: 1605d7514052573d77a7381044dbbf1d
    split: test
    png_sha256: 28150c75dfb67c9b7ebbc460e810a6edb289f5a22814f2bf2348e8a5737ea3ae
  he_17bed9df:
    building: 17bed9df1e0c637ade13359e6fb90dee
    split: train
    png_sha256: 6a962a2ddab02910c9cd2f3af391920319f52287088192561e4d053ccf81bc7c
  he_18ba005a:
    building: 18ba005a3e803acdb2a601310c6bf99e
    split: train
    png_sha256: 38b7b1c15de90dfb7c65f165eba4386a9fbbaae7b152efd44dc2d29cf1c4291e
  he_1bc09701:
    building: 1bc09701bb4885210331bd1ac2a87a53
    split: validation
    png_sha256: 9db27ed83ad7549cb57a0d1043662ffefdb7fa35c0ed2a3544864eb49891a683
  he_1dfb7bd5:
    building: 1dfb7bd5d9a447175a9719096fbacea7
    split: train
    png_sha256: 4adc223cd6803e3d28c82872321aef154f842b528de8dd662b11bf71de2e707a
  he_1eb932a2:
    building: 1eb932a28c3b80449c06b59a35fbf549
    split: train
    png_sha256: 6ac936ce2812ed1e6971cffdde98bbe43a8505ff90ca9bd98db813d4786ec7f2
  he_1ee1491a:
    building: 1ee1491ac498ef5329df484ed923a528
    split: train
    png_sha256: 1234d5850f9262e0875e79b8e35ae22ac209304d6199d40e3a15683f6fad3d4e
  he_20ec9ec7:
    building: 20ec9ec7f8783ee18b3c9da7bff12b0e
    split: train
    png_sha256: e3f3d789f7f8b806f1c5de1a9bcfa2ef0e896dc06ce4dfb75ed0758ab4de16f0
  he_237f8013:
    building: 237f80139e1659ec0232b6c7e6bd3e21
    split: train
    png_sha256: afa2eca0c4f69f61f93c70d1e2f7246880fdf340e6ac00c0c1fcac70b736617d
  he_276998d4:
    building: 276998d4404a1583bae34289c4e0f5cb
    split: train
    png_sha256: ec337aa9cb43480a86ca67510c3fc47c8a60abb76ff3fdae08e77c8a31819b38
  he_2b2708ca:
    building: 2b2708ca22bd10a1ed478e325fe4d817
    split: test
    png_sha256: 2b501bc28bab92541b714d0bba641a6aeeb0a3a2884cd46343684000a29f6fc5
  he_2f4c7e91:
    building: 2f4c7e9107e7c662341a6db410acf706
    split: validation
    png_sha256: 446265e3418c671884e69ff74a34f5e447a9d1789ce6cc532d33b6819c3d1c82
  he_34112309:
    building: 3411230979eb39e0cfb8c5d984b39f89
    split: train
    png_sha256: e4d0d1470cc671dcba56895142a689d984474b6834e2063786fdaef10f9fd2ed
  he_34a61b6a:
    building: 34a61b6aa2208127fa3fcdb33bae8311
    split: train
    png_sha256: 39acde18f73bef9263ddd17887c0fef39a151860f7a994bb5f8e6705c2899774
  he_3cfee30b:
    building: 3cfee30bae02d032b984d648b49ec944
    split: validation
    png_sha256: 139d32cd031cf1a067d0830ce59a4c0f66371697bfeeb5f2e142ea509089ccee
  he_3f422818:
    building: 3f42281855fabaf3b070f3cd1daa014b
    split: validation
    png_sha256: 99d287f4af4b4975480e93e19ab5f4d96bdf34ba9f1a6969c0735a12d5ca2ea8
  he_4244ce90:
    building: 4244ce9026a4eb5e1dff61d805612849
    split: train
    png_sha256: 6d7c2a621aa1b2aae272049e39a833b2436c72d79b1e4eb73aebb20f957e9643
  he_448e9d32:
    building: 448e9d32c2ac7a1cc43be3ef963b73e8
    split: validation
    png_sha256: e515e4e959aaf8ce0ca3918f977c9c9d65e2db43c59813318d5603f9b21aad75
  he_49a664d9:
    building: 49a664d991bafab199873aa1176efb64
    split: train
    png_sha256: 4ab1d30e87470a594bb5a31d53337d261763f1a82aa2b64b6e674e4c5417b05f
  he_4b85e003:
    building: 4b85e0035a924a597b4c040dd8dedba1
    split: train
    png_sha256: 9965b9ca40425143609757643ad78e85378085f607669c63621dd38ec0189143
  he_4c2c2164:
    building: 4c2c216443c226b32e14d5919fd7a19d
    split: train
    png_sha256: 84ae1548324175c098a86a74ae3bc9a268ddfb6bee36b4177b9f9dfee915b34b
  he_4debe413:
    building: 4debe413a2b56679a9450e1357343406
    split: train
    png_sha256: 5d50e6f10f41e9e83e9a2a992d9c0b4040f96ba91d328d517f595caf1e095bd5
  he_4e7034e3:
    building: 4e7034e3b1d9ca9ea7abec588c4efffb
    split: train
    png_sha256: 03a7b7251dc902414cf9eb313f370e3033894bc6810508fcb0bdd7811c1ef8bb
  he_4f6576b7:
    building: 4f6576b767f76d502a92638a81118843
    split: train
    png_sha256: 0a2579eadea3bed7bba13058fdfe7a53b16411102285a58faee9ea75ef55c244
  he_4fe59c03:
    building: 4fe59c031b761e642e2e1d66b0c68dcc
    split: train
    png_sha256: 3cf3cfd36667947519b42ba5999d893b4c08c533d2911b00912406ad80493f73
  he_51891573:
    building: 51891573772f43079d897e96d53cc30e
    split: validation
    png_sha256: eca6487f4ee4e846eac95073c28220c9312a9c6bded51907317b5126d67d6b9d
  he_54e1491a:
    building: 54e1491a6040a56d3cf7d1addaf72538
    split: test
    png_sha256: 6fa546b3837669e18eadb3295378851fe0c5c87ee1279ad837501d3d05e6928e
  he_5a5ec7bd:
    building: 5a5ec7bdf3f6306c347538836d5c0531
    split: train
    png_sha256: 67805ee545cea230dfcbdfcd7c1eab8f653b3b1e9cf3db6c70c939eee34a3fe3
  he_5c4be780:
    building: 5c4be780b96b712ac871b4812ed81222
    split: validation
    png_sha256: 6dfb9bfc84856674f712cd1bc51c4bef01abf26c2a1c0d4e45f279f0946c49fe
  he_5cd3a21a:
    building: 5cd3a21a8d7b88afd56401c6bde47292
    split: test
    png_sha256: d3fc051721e567f05f75cdc1026f4209a15319423363d2a800a27295437d9ede
  he_5d141b82:
    building: 5d141b82d9ba1580249fc4908f8fb967
    split: train
    png_sha256: f573e4412ea62de569d17a49f42f4fe33319784adf1bd3c0e9678d07565d10e9
  he_604846b5:
    building: 604846b5e542c957b2691c0d850dcead
    split: test
    png_sha256: 1bc2e5383ad317c66a6fb7a5df7c880c3e71124a745c51ea6ce73550ef8c6764
  he_60be0f23:
    building: 60be0f23f295850c567fa0fd34ed4be6
    split: train
    png_sha256: bc5c1e68d257d7859e2ed21ea6b12d0d60bfe96ddc037ed1514b6c82a3b3b884
  he_616b8b90:
    building: 616b8b905c793034ca57032351589df0
    split: test
    png_sha256: 55c74557d24f5874f3b56bcc8e6cca389926e526733bb201f8a1b4df5d6c16b4
  he_61b1d655:
    building: 61b1d6555f6ba6281deed0bd6fc33571
    split: train
    png_sha256: e379996389701cac60d265d08270f21763bd23803dcfa2beeb5b13bd87180035
  he_64c52b00:
    building: 64c52b00b42358ad15b441eaa8d062c7
    split: train
    png_sha256: bf85262644a1da56e8d550bd4ac0e45a8fd9e39e8566949df94338a2b136aa79
  he_65af9a4e:
    building: 65af9a4e378b3f4f348fdb06a85dade2
    split: train
    png_sha256: c0207788881e114e59dced832bc72458146c98ead892743afeb04753558b67ad
  he_6815f907:
    building: 6815f907d9cec0cfac362a084419b393
    split: train
    png_sha256: d2d54ab85dc060c0fbf4c8a754144b33f5055a3052bd36f5b64afe49e7dae286
  he_68a29567:
    building: 68a295672614b984936fc05b8e7ee6a4
    split: train
    png_sha256: c5e58e49fea9e30bc1f96a5444b376cca41bda2fd3d57a31f691ac366c610984
  he_690efad6:
    building: 690efad68335f9f8e7f2afcc6fb9176f
    split: train
    png_sha256: 3a4f422902bca45fb56ab2837edc7914e8fd28abd8b2a2c633938c3b39f6cc1d
  he_6a8bc0f2:
    building: 6a8bc0f27a6c62d83771c958dd6bb618
    split: test
    png_sha256: f865101f41c03b145fbcc911e42d3fceb0d9790da3b37047261dcdd74b4fc66c
  he_76d71987:
    building: 76d71987631686644bcebcbad31c9a50
    split: validation
    png_sha256: 391ca39a6fe9019741c504ba3b5f79982e4553d8d1ad0353e6ab8fb8730630e3
  he_76ef973a:
    building: 76ef973a635961095258642b9366fa76
    split: train
    png_sha256: dc8fd8a078d67cb9cee86cced4b443c756980dcb93fc4954621b408d68d96dbb
  he_7ac87bcd:
    building: 7ac87bcd72c3b26fd9b32b526f5b7fbb
    split: train
    png_sha256: bd86663eccf6f646cbfcb6cc93c036a2181f1b57474a3d2701abf81893187437
  he_7bc43487:
    building: 7bc43487deb0a2057a80684deb820eb9
    split: test
    png_sha256: a6759912207b5700beb411c98b2f776ab5dc7a7dab4b1417a40ee9ddb243b3aa
  he_7d782cd8:
    building: 7d782cd83f616e69253681c20a40fa30
    split: train
    png_sha256: c4c08ba44dc05707dcf9b2a81d43f0cd3225d8461e35aaa5d49992c3b31ac8fd
  he_7e2f110c:
    building: 7e2f110c3d2c50a3281ab5cdecbc0d9e
    split: test
    png_sha256: c010a68c6128f41efc77ceab0cef3879c7252619def43431bcf6b15254560b02
  he_807255ea:
    building: 807255ea61deda06d73c6cdce4e942bd
    split: train
    png_sha256: fb96c9301644829d5d5262bca13da12abddca884715b6b0dcdba4ad3b3850fb8
  he_84537130:
    building: 84537130db405533cae059ab74c5292e
    split: train
    png_sha256: c8748ea49878d8a1a402fda5ec0c31c287528cc4bed79b7be954d583a528e1a9
  he_854a08a4:
    building: 854a08a4376da62034773cb9fae1254b
    split: train
    png_sha256: 949b62d33a2d6d714f94cfc3439296fd200ab2bb53bbf061f6c4cb841233d26b
  he_86f522a2:
    building: 86f522a28bf6aa41317af216c2061126
    split: test
    png_sha256: 3de381c09f85334e32248b4e05a55d09f4a33231c0be7caefbdeb14baedf067b
  he_8ab95392:
    building: 8ab953924af01334dbbf3f963d8411f3
    split: train
    png_sha256: 40308f860ce1532cceff731f5d19fae781eb01840d6a172087ffeb473b9dfd66
  he_9054307f:
    building: 9054307fc512d3ee57b165ed4e7adae6
    split: test
    png_sha256: 4b682270580f2d9c251c051cbcc971121b7dbf1e30e90f52d86a29235504c0ba
  he_90a44c11:
    building: 90a44c1170f1b3129e04060e8d9bb9fb
    split: validation
    png_sha256: be157ac1c7380fb1cd63bc17530670c69b81214d552af69d94d3c1a199090a9c
  he_9179523a:
    building: 9179523af98c9b99d054dcc8cb08e678
    split: train
    png_sha256: 5925862970abe3809086567cd0b486647aca4063e271fc993e9be02b276d678a
  he_93c29e03:
    building: 93c29e038aa69692dd9fffd3b6eea1e1
    split: validation
    png_sha256: cb35e62ef446e110a3c1b1fd0eb735365a55458077a364a9477b8bb7906e04d8
  he_95144b9b:
    building: 95144b9b8ec8bdbb0ea798cff4a15fa3
    split: train
    png_sha256: 34b08686e759154b9016b8e90f8609124b52a5bb5f2710f781870992e1d49f97
  he_96f2aec8:
    building: 96f2aec89100d5370c54aa563089be38
    split: train
    png_sha256: d9d0be468f2f02246446603d91f718bf7b96ba256fd0dcc750b6358e0326bdc5
  he_985ab986:
    building: 985ab986f278c76d64e4d7e1d42767d0
    split: train
    png_sha256: 2562e8d24be15719f62b9ab18d91870679fd4c819a29ce305f27478f6cae2ce0
  he_98740d07:
    building: 98740d07ac93abcc3f7db3390f68b18d
    split: train
    png_sha256: cd71ed37a92c50b5938d55834edc8af83d12998826595636c94a53e3ac54fee8
  he_9a23603e:
    building: 9a23603e61809a435ac37df8c8cf6e33
    split: validation
    png_sha256: b4a8d58bd27147813b69ae1fa4a1f239235c7a15f41f7cb039deeb0c9972b568
  he_9acd13c0:
    building: 9acd13c0338b9507652b722cc3956aca
    split: train
    png_sha256: c2dcc1df63b2300e3d2d96b00b974e9b7675d7db307f0193902b68ff390a7653
  he_9c877717:
    building: 9c8777172bb27ff4bdcc495a1954acaf
    split: train
    png_sha256: 44464cf67bd7a00e0018f458982fa630c0e9d5c854ae6758981decac6f2597b2
  he_9ce9ab50:
    building: 9ce9ab501a92ac343ab5f176545881c5
    split: train
    png_sha256: bc9e27d6314908b11e71bb2d36f218c6097e30f203091787053e5b470ca7a784
  he_9cea230f:
    building: 9cea230f67d0a5a2fb1dd857e1f4393d
    split: train
    png_sha256: 3f614c57a266480e459f8d186b4fbc15ad5ca32f7680ec4d2acd22ce8d04fc45
  he_9f3a3b49:
    building: 9f3a3b4917610fcc335719b8ed600b87
    split: validation
    png_sha256: d2485f91def1922314d0d04b71bd409c4612b54665c8156a70cf374063c77c0f
  he_a13f74d4:
    building: a13f74d49ed20b6b2310cb309122164e
    split: train
    png_sha256: f3d7fb1261b378ddb9ff42b8e443c29f2fcc22bdcb915e2c4cfff71e14538c3d
  he_a76db2d9:
    building: a76db2d95f65641d03d27393ea4775aa
    split: validation
    png_sha256: 7fd6b53f6ccd61d8ee0652576dfce18e2a47a9ab5a72e45f9708f4be9bb2a86c
  he_afa1539b:
    building: afa1539b6dbf775cc9144bd00c7bed61
    split: train
    png_sha256: 544f8a2e07e34f80642541ede81ab0c3c63d14fb93d7444c16e0841dd879f1e5
  he_b483e3de:
    building: b483e3de6e1fa343b9ac310b7eeb3bf0
    split: train
    png_sha256: 122e0d7282355e6f25c55878576e29968ad9a777ccf753622ae6cd4a355a16b5
  he_b7e31389:
    building: b7e31389f48ff4d00858da127f0b0969
    split: train
    png_sha256: 6f46e57f31d94cd83f8e465c2952ba0f4725db34cc76039819e74b16166049f7
  he_bac4dcda:
    building: bac4dcda228fc817cb50af1145d31522
    split: validation
    png_sha256: 8541d162723d5a9e131e9aa491e13fa7c42388d899c76a6ee5e6da7a1afd1358
  he_bedbbcf6:
    building: bedbbcf649b8d1695df1def85037934b
    split: train
    png_sha256: ed6b92f7682499da6d37f3e38dd626557dce98d5254b2a44ce835679a7608fa8
  he_bf8ba5b6:
    building: bf8ba5b68230d85eba6ad65460ff976d
    split: test
    png_sha256: 859f2b3776fe20dcf40c81374d5a9e01ca46a01b14408aa1656a0d3b5936f915
  he_c39479aa:
    building: c39479aa09b0844b2650fa43fb454d9a
    split: validation
    png_sha256: 982d4f99bc63f2684e6913e521c0d9defc4ccac6112aad607bf9b001eb415a4b
  he_c4513f5d:
    building: c4513f5dfd084681ed2d0c24e85b9cf7
    split: test
    png_sha256: b0f963d1200850bdfb386ce8109dd396f47b1ee515d37360b1fe53fc260f8709
  he_c4febc84:
    building: c4febc84d0497ead45859309bd66ac6a
    split: test
    png_sha256: f9d97ca9cb9afd9c9181bff5448013bc12bfe1c7f3ad89f5610d2af6f17e0d6e
  he_c9e513fa:
    building: c9e513fa21194b53e441291d493c5622
    split: train
    png_sha256: 0eaf24b8205b0093f4aba5a01b2a950a1b1042475e1d8b24f04335a4d520ed1b
  he_caeb961c:
    building: caeb961ca077643a41af4a20f905304f
    split: train
    png_sha256: 6b719dcf20e8246244cce7ac5e5907a9fe8a89b31b07bd44fd58c244a2bbbc19
  he_cd2b548a:
    building: cd2b548a3c1ffaee6b12e32507e70312
    split: test
    png_sha256: af222fb974e514e4cba5158648b26624d6ed8eae8fd97141997d6cb506817fc4
  he_dbbb5210:
    building: dbbb5210699e2631f4eb018ee427332d
    split: train
    png_sha256: d77fac8f75dfde28952f1ab9848c866a3183eaa143cf31acf6f149dc78001b6f
  he_de4dbed7:
    building: de4dbed7c6c953265a14deba8d8c1394
    split: train
    png_sha256: f7b89e7159d5251ea111e338e1f7b8d3b3eb36ea36cbaeb88a2a8c91889fa8f8
  he_de905db7:
    building: de905db7995513572d12d69cc808de89
    split: validation
    png_sha256: 05e0d51ac2a27b0361c2cbefa87e288a6daf2a6e66f4ad53f0f872f6ce972316
  he_e34451ea:
    building: e34451ea842f4dd561e928f5f64682b5
    split: train
    png_sha256: cad791018e4440943567083fc10955abf2d9167d297b1ff28530121b8677e25a
  he_e361c5df:
    building: e361c5df79f2c9b8f9b31b2446ebe2e4
    split: test
    png_sha256: 9d7193a69f298dde405ba9fb66199d54ada19edc8a283968a1fa404d93aeeb54
  he_e3fb5a6f:
    building: e3fb5a6fae75bcbfca2328fbff01c934
    split: test
    png_sha256: 0dbec587e1bec3c5d4d2979d0af42e79e5d28a99f1f39754c6ab6b996a09cf19
  he_e4de1d1a:
    building: e4de1d1a1d99586ec0668a2b77efce88
    split: train
    png_sha256: 1d0a21f3767d322509ce2458485d22b300e8ef6002f489def627f07219189fd7
  he_e4f49a18:
    building: e4f49a1802d14b0e80942d880341b176
    split: validation
    png_sha256: e08a0b9f30bd7d391b5f27ebb96ca29852fe3d771778b7b07f38267e4cbd590b
  he_e81c3a06:
    building: e81c3a0661a8d278515a7216069e6465
    split: test
    png_sha256: 62ba39da543fe6173401183a9c904700e6bdc7a89fdca30f00539f2e1b9de663
  he_ea1b2b09:
    building: ea1b2b093d91090fdf8984d02c89bd33
    split: test
    png_sha256: 9667148a1010596b3a6121f844194b17217608242477d47bc46f58e4b996dcb1
  he_ead424c4:
    building: ead424c4f19d4c03a057613e2a37d990
    split: train
    png_sha256: 1437f4ac89c7ed262936143ebd341ae55524a0f990a014311732ed45d50daf45
  he_f65c82a9:
    building: f65c82a9b9500c1fbdbf94c21934237e
    split: validation
    png_sha256: 27d5435a121622621d6b5f7597ba37b9637d75af091893ccdfa5215456ecd3aa
  he_f692458e:
    building: f692458e0c3a983bc67071d39f585936
    split: train
    png_sha256: 7aa77365ad6b1ea1cf90ea08615b2cbca3f191fc92eaaecb565a1c255725621a
  he_f841045c:
    building: f841045c9d09c218d18a107dce9f263c
    split: test
    png_sha256: 250851bb105d1fe9630af4546ae634026ab2d4894a54d3d20b45f997bb4f7e3c
