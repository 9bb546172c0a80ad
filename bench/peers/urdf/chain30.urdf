<?xml version="1.0"?>
<!-- Written by bench/peers/urdf/make_chains.py (seed 30); do not edit. -->
<robot name="chain30">
  <link name="base">
    <inertial>
      <origin xyz="0.0493485008 0.0492571994 0.0364013303" rpy="-0.340098978 0.341902731 0.0995547289"/>
      <mass value="3.07816313"/>
      <inertia ixx="0.0211476324" ixy="-0.00252490872" ixz="0.00162221024" iyy="0.0265736536" iyz="-0.00191251538" izz="0.018646099"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0.0667940264 0.0755470572 0.213605955" rpy="0.0492866951 -0.605316556 -0.667085912"/>
    <axis xyz="-0.8 0 0.6"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="-0.0388249981 -0.000554958035 0.0463791078" rpy="0 0 0"/>
      <mass value="2.454824"/>
      <inertia ixx="0.0348064201" ixy="-0.0012004349" ixz="-0.00259242519" iyy="0.0317785983" iyz="-0.00225152412" izz="0.0365456008"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0603323177 -0.0396751732 0.07008562" rpy="-0.359486921 -0.259538993 0.377489041"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.0362662216 0.0448462831 0.0780027658" rpy="0.43727116 0.444843829 -0.0257461974"/>
      <mass value="1.34723337"/>
      <inertia ixx="0.0197767194" ixy="-0.000233126123" ixz="-0.00307415323" iyy="0.0145028865" iyz="-0.00208024955" izz="0.0119880826"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="-0.00229590742 0.0692056125 0.113417188" rpy="-0.342161725 0.273321508 0.244968966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="-0.00682623543 0.0239644608 0.09300461" rpy="0 0 0"/>
      <mass value="2.12096658"/>
      <inertia ixx="0.0249826546" ixy="-0.00526555656" ixz="0.0043704417" iyy="0.0263438158" iyz="-0.00405986182" izz="0.0286134508"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="-0.0191746203 0.0200714909 0.145569797" rpy="0.416226053 0.201336883 0.272605668"/>
    <axis xyz="0 0.6 -0.8"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="-0.0380461501 -0.0165388811 0.00490497416" rpy="0 0 0"/>
      <mass value="1.24502194"/>
      <inertia ixx="0.0181324888" ixy="-0.00133437568" ixz="-0.000576413124" iyy="0.0164677888" iyz="-0.00371454489" izz="0.0220788569"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="-0.0393865575 -0.0173185936 0.246881858" rpy="0.189563006 -0.648240411 -0.0801529875"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.0367421477 -0.0110306967 0.0109880433" rpy="0 0 0"/>
      <mass value="0.218779221"/>
      <inertia ixx="0.00338793171" ixy="-0.00036994651" ixz="0.000480207566" iyy="0.00344150189" iyz="0.000428736496" izz="0.0030291204"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.0538767898 -0.0490201337 0.194362405" rpy="-0.0332449093 -0.500147254 -0.104568085"/>
    <axis xyz="0.48 0.6 0.64"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="-0.0157825418 -0.00213799792 0.0671296876" rpy="-0.0109141398 0.262369808 0.0741337294"/>
      <mass value="2.92370708"/>
      <inertia ixx="0.0334538964" ixy="0.00874286929" ixz="-0.0041786609" iyy="0.0396944127" iyz="0.00293407288" izz="0.0443747417"/>
    </inertial>
  </link>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="-0.0516193877 -0.041168433 0.171017108" rpy="-0.55200022 -0.41906999 0.334931033"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link7">
    <inertial>
      <origin xyz="0.00174626003 -0.0195928423 0.0896656342" rpy="-0.271536729 0.199949224 0.09766662"/>
      <mass value="0.498319044"/>
      <inertia ixx="0.00602055672" ixy="-0.000394750476" ixz="0.000526250054" iyy="0.00349262234" iyz="0.00284147051" izz="0.00490641905"/>
    </inertial>
  </link>
  <joint name="joint8" type="revolute">
    <parent link="link7"/>
    <child link="link8"/>
    <origin xyz="-0.05798717 -0.00911958918 0.199625262" rpy="-0.388387547 0.208747263 -0.499329768"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link8">
    <inertial>
      <origin xyz="0.0334387744 0.0272568224 0.0180375634" rpy="-0.401900229 0.244456051 -0.0362187285"/>
      <mass value="0.660982082"/>
      <inertia ixx="0.00538546101" ixy="0.000445889447" ixz="-0.00139281035" iyy="0.00749912253" iyz="-0.0016998883" izz="0.00800088962"/>
    </inertial>
  </link>
  <joint name="joint9" type="revolute">
    <parent link="link8"/>
    <child link="link9"/>
    <origin xyz="-0.0651326341 0.0697590886 0.0689309777" rpy="-0.637117359 0.560248842 -0.0660289267"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link9">
    <inertial>
      <origin xyz="-0.0149441457 0.00135423127 0.0481735364" rpy="0 0 0"/>
      <mass value="2.59424043"/>
      <inertia ixx="0.0268544313" ixy="0.00309405306" ixz="-0.00176865749" iyy="0.0157455991" iyz="0.00753363198" izz="0.0292821668"/>
    </inertial>
  </link>
  <joint name="joint10" type="revolute">
    <parent link="link9"/>
    <child link="link10"/>
    <origin xyz="-0.00261743471 -0.00772656154 0.0657310277" rpy="0.319300564 -0.457283278 0.14562739"/>
    <axis xyz="-0.8 0 0.6"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link10">
    <inertial>
      <origin xyz="0.034470427 0.00306392462 0.130187862" rpy="0 0 0"/>
      <mass value="0.214054145"/>
      <inertia ixx="0.00272833168" ixy="-0.000156332" ixz="-0.00014336891" iyy="0.0029721314" iyz="-0.000307182801" izz="0.00190998747"/>
    </inertial>
  </link>
  <joint name="joint11" type="revolute">
    <parent link="link10"/>
    <child link="link11"/>
    <origin xyz="0.0208671438 -0.0622042776 0.205222745" rpy="-0.0963671475 -0.312675079 -0.542027453"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link11">
    <inertial>
      <origin xyz="-0.0319082308 0.0193471057 0.12807611" rpy="0 0 0"/>
      <mass value="0.702101096"/>
      <inertia ixx="0.00832813186" ixy="-0.000640827151" ixz="0.000642838379" iyy="0.00784092499" iyz="-0.000838386648" izz="0.00657942257"/>
    </inertial>
  </link>
  <joint name="joint12" type="revolute">
    <parent link="link11"/>
    <child link="link12"/>
    <origin xyz="-0.0202042822 -0.0426271673 0.113382462" rpy="-0.670833177 0.236375582 -0.497982786"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link12">
    <inertial>
      <origin xyz="0.0110859745 -0.0273981527 0.0105473976" rpy="0 0 0"/>
      <mass value="1.60298572"/>
      <inertia ixx="0.0226635516" ixy="-0.00255357354" ixz="0.000723139618" iyy="0.0265684688" iyz="-0.000960607105" izz="0.0237627186"/>
    </inertial>
  </link>
  <joint name="joint13" type="revolute">
    <parent link="link12"/>
    <child link="link13"/>
    <origin xyz="-0.0619050582 0.00514277939 0.269055028" rpy="0.474031449 0.358658829 -0.633933563"/>
    <axis xyz="0 0.6 -0.8"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link13">
    <inertial>
      <origin xyz="-0.0317837544 0.0498140001 0.0520120813" rpy="0 0 0"/>
      <mass value="0.288558046"/>
      <inertia ixx="0.00424941728" ixy="0.000561495947" ixz="-0.0009802405" iyy="0.00422031586" iyz="0.000955512754" izz="0.0029607652"/>
    </inertial>
  </link>
  <joint name="joint14" type="revolute">
    <parent link="link13"/>
    <child link="link14"/>
    <origin xyz="0.0461659301 -0.0434475324 0.279411735" rpy="0.167262498 0.269725948 -0.182574736"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link14">
    <inertial>
      <origin xyz="-0.0205419012 -0.010145742 0.0747576444" rpy="0.212589629 -0.382062268 -0.461271664"/>
      <mass value="2.25083383"/>
      <inertia ixx="0.028457299" ixy="0.0032142089" ixz="-0.000224679185" iyy="0.0387270033" iyz="-0.000607183514" izz="0.0276473867"/>
    </inertial>
  </link>
  <joint name="joint15" type="revolute">
    <parent link="link14"/>
    <child link="link15"/>
    <origin xyz="0.033474589 -0.00410573186 0.29534772" rpy="0.157157585 0.103930697 0.103028667"/>
    <axis xyz="0.48 0.6 0.64"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link15">
    <inertial>
      <origin xyz="-0.0108997567 0.00330729833 0.12842604" rpy="-0.359149772 -0.463399663 -0.0242712337"/>
      <mass value="0.48280002"/>
      <inertia ixx="0.00232248714" ixy="0.000314053197" ixz="0.000592805997" iyy="0.00477946921" iyz="-0.000683139817" izz="0.00614190203"/>
    </inertial>
  </link>
  <joint name="joint16" type="revolute">
    <parent link="link15"/>
    <child link="link16"/>
    <origin xyz="-0.00750518786 -0.0770809333 0.129607387" rpy="-0.342808003 -0.466721206 -0.106652705"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link16">
    <inertial>
      <origin xyz="-0.0195533449 -0.00856138674 0.01895043" rpy="0 0 0"/>
      <mass value="0.425712837"/>
      <inertia ixx="0.00274999511" ixy="-0.000300949911" ixz="-0.000228520715" iyy="0.0023477589" iyz="-0.000240663003" izz="0.00301724569"/>
    </inertial>
  </link>
  <joint name="joint17" type="revolute">
    <parent link="link16"/>
    <child link="link17"/>
    <origin xyz="0.054610333 -0.0618753488 0.247394707" rpy="0.200606601 0.505732279 0.582153389"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link17">
    <inertial>
      <origin xyz="0.0471318504 -0.00129001359 0.0593769778" rpy="0 0 0"/>
      <mass value="2.43965876"/>
      <inertia ixx="0.0336865183" ixy="-0.00580836764" ixz="-0.00400571326" iyy="0.028076789" iyz="0.003553481" izz="0.0247197293"/>
    </inertial>
  </link>
  <joint name="joint18" type="revolute">
    <parent link="link17"/>
    <child link="link18"/>
    <origin xyz="-0.000158909236 -0.0136518121 0.138528372" rpy="0.328520071 -0.383688617 0.367340447"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link18">
    <inertial>
      <origin xyz="-0.0113051338 -0.00286751413 0.0712164686" rpy="-0.357780258 -0.414612639 0.235914223"/>
      <mass value="1.08073755"/>
      <inertia ixx="0.00840315223" ixy="-0.00169076991" ixz="0.000390622923" iyy="0.00661617809" iyz="-0.00134061292" izz="0.0111958503"/>
    </inertial>
  </link>
  <joint name="joint19" type="revolute">
    <parent link="link18"/>
    <child link="link19"/>
    <origin xyz="0.0366880079 -0.0677510724 0.103961631" rpy="0.615663098 0.324438783 -0.686195343"/>
    <axis xyz="-0.8 0 0.6"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link19">
    <inertial>
      <origin xyz="0.0320799104 -0.0416833979 0.0757337011" rpy="0 0 0"/>
      <mass value="1.42446873"/>
      <inertia ixx="0.0237414685" ixy="-0.00431996641" ixz="0.00345113454" iyy="0.0151490877" iyz="0.00311903686" izz="0.0200656372"/>
    </inertial>
  </link>
  <joint name="joint20" type="revolute">
    <parent link="link19"/>
    <child link="link20"/>
    <origin xyz="0.0550065495 0.0449450104 0.246858066" rpy="-0.385381479 -0.0786105359 -0.38359048"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link20">
    <inertial>
      <origin xyz="-0.0224448258 0.0465379599 0.00892896699" rpy="0 0 0"/>
      <mass value="2.80586621"/>
      <inertia ixx="0.00995768986" ixy="-0.000715944598" ixz="-0.00179458544" iyy="0.0121729005" iyz="-0.00357939956" izz="0.0168502022"/>
    </inertial>
  </link>
  <joint name="joint21" type="revolute">
    <parent link="link20"/>
    <child link="link21"/>
    <origin xyz="-0.0699454155 -0.0305805101 0.0562884429" rpy="-0.0828569994 0.238822873 0.499904836"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link21">
    <inertial>
      <origin xyz="0.039872563 -0.0296107704 0.022122584" rpy="0 0 0"/>
      <mass value="1.92160952"/>
      <inertia ixx="0.0269356801" ixy="-0.0022510385" ixz="0.00335220934" iyy="0.0269851106" iyz="0.00506567733" izz="0.0171158373"/>
    </inertial>
  </link>
  <joint name="joint22" type="revolute">
    <parent link="link21"/>
    <child link="link22"/>
    <origin xyz="0.0459204441 0.0476860074 0.141493527" rpy="0.603759656 0.172718514 -0.539041025"/>
    <axis xyz="0 0.6 -0.8"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link22">
    <inertial>
      <origin xyz="0.0440249668 0.0465397668 0.0737800299" rpy="0 0 0"/>
      <mass value="2.6539784"/>
      <inertia ixx="0.0361586755" ixy="-0.00025279222" ixz="-0.00630901469" iyy="0.0320558042" iyz="-0.00260125742" izz="0.0328034272"/>
    </inertial>
  </link>
  <joint name="joint23" type="revolute">
    <parent link="link22"/>
    <child link="link23"/>
    <origin xyz="-0.0193142816 -0.0327060774 0.200884381" rpy="-0.235236004 0.590734599 0.301964003"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link23">
    <inertial>
      <origin xyz="0.0156812618 0.0129158839 0.125693753" rpy="0.381029709 0.0123098467 0.361625479"/>
      <mass value="2.53073903"/>
      <inertia ixx="0.0266885485" ixy="0.0105431721" ixz="-0.0156099936" iyy="0.0369601338" iyz="0.0105219659" izz="0.0292294697"/>
    </inertial>
  </link>
  <joint name="joint24" type="revolute">
    <parent link="link23"/>
    <child link="link24"/>
    <origin xyz="0.0758643214 0.0483000506 0.249795383" rpy="-0.439690636 0.18348539 0.233317041"/>
    <axis xyz="0.48 0.6 0.64"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link24">
    <inertial>
      <origin xyz="-0.0498308352 -0.00476188909 0.103248141" rpy="0.4428214 -0.479702452 0.456741544"/>
      <mass value="2.97236016"/>
      <inertia ixx="0.039769251" ixy="0.000615039966" ixz="0.000839128239" iyy="0.0488158438" iyz="-0.00195643769" izz="0.0422269941"/>
    </inertial>
  </link>
  <joint name="joint25" type="revolute">
    <parent link="link24"/>
    <child link="link25"/>
    <origin xyz="0.0201357129 -0.00456239074 0.202017794" rpy="0.185496047 -0.668718168 -0.00549123489"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link25">
    <inertial>
      <origin xyz="-0.0141067743 -0.00495963684 0.0421716594" rpy="-0.231517704 -0.383532163 0.419892792"/>
      <mass value="2.60406645"/>
      <inertia ixx="0.0296324795" ixy="0.00230411147" ixz="6.54427036e-05" iyy="0.0183765985" iyz="6.17287525e-05" izz="0.0304614531"/>
    </inertial>
  </link>
  <joint name="joint26" type="revolute">
    <parent link="link25"/>
    <child link="link26"/>
    <origin xyz="0.0401417709 0.0580560141 0.16022469" rpy="0.432967906 0.565488779 0.183178951"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link26">
    <inertial>
      <origin xyz="0.0265151562 0.0289388139 0.00545493298" rpy="-0.15773789 -0.240323876 -0.404559852"/>
      <mass value="0.436067367"/>
      <inertia ixx="0.00408489345" ixy="0.000537063864" ixz="-9.84832414e-05" iyy="0.00566291328" iyz="-0.000170231388" izz="0.00725067781"/>
    </inertial>
  </link>
  <joint name="joint27" type="revolute">
    <parent link="link26"/>
    <child link="link27"/>
    <origin xyz="-0.0488890775 -0.04990705 0.073650797" rpy="0.367402431 0.618203299 -0.426340913"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link27">
    <inertial>
      <origin xyz="-0.0480177674 0.0021745499 0.102247719" rpy="0 0 0"/>
      <mass value="2.49135261"/>
      <inertia ixx="0.0247173587" ixy="-0.00899081603" ixz="-0.0137211174" iyy="0.035107917" iyz="-0.00198463852" izz="0.031963477"/>
    </inertial>
  </link>
  <joint name="joint28" type="revolute">
    <parent link="link27"/>
    <child link="link28"/>
    <origin xyz="0.0442367105 0.0322833092 0.0733982139" rpy="0.241364139 0.592104674 -0.271127379"/>
    <axis xyz="-0.8 0 0.6"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link28">
    <inertial>
      <origin xyz="-0.0456781104 0.00156153631 0.127171261" rpy="0 0 0"/>
      <mass value="2.33924186"/>
      <inertia ixx="0.0405667649" ixy="0.00235796587" ixz="0.00365339292" iyy="0.0347028371" iyz="0.00467373163" izz="0.0268878716"/>
    </inertial>
  </link>
  <joint name="joint29" type="revolute">
    <parent link="link28"/>
    <child link="link29"/>
    <origin xyz="0.0460129609 0.0195218169 0.0918849398" rpy="0.51745985 0.319746624 0.357457617"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link29">
    <inertial>
      <origin xyz="-0.0125152367 -0.0271689576 0.124902677" rpy="0 0 0"/>
      <mass value="0.62351664"/>
      <inertia ixx="0.00620688728" ixy="-0.00116723611" ixz="0.00136236822" iyy="0.00806298881" iyz="0.000339844192" izz="0.00849245516"/>
    </inertial>
  </link>
  <joint name="joint30" type="revolute">
    <parent link="link29"/>
    <child link="link30"/>
    <origin xyz="0.0133862686 0.0302232348 0.102106722" rpy="0.404100122 -0.038447597 0.643327203"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="100" velocity="10"/>
  </joint>
  <link name="link30">
    <inertial>
      <origin xyz="0.0165407747 -0.00972790636 0.136345129" rpy="0 0 0"/>
      <mass value="1.99564101"/>
      <inertia ixx="0.0095785477" ixy="-0.00118276624" ixz="-0.00435464624" iyy="0.0172211484" iyz="0.00178021598" izz="0.0183498292"/>
    </inertial>
  </link>
</robot>
