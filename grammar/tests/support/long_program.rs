//! A long, realistic IRL program for throughput and memory measurements (shared by the
//! bench and the release-only throughput test).

/// One routine of 40 lines; the program repeats it with fresh names.
pub fn routine(i: usize) -> String {
    format!(
        "PROCEDURE station_{i}(INT : n; VAR REAL : acc);
VAR
    INT : k, m;
    POSE : above, below;
BEGIN
    above := ((400.0 + n * 1.5, 0.0, 300.0), ORIZYX(0.0, 180.0, 0.0));
    below := ((400.0 + n * 1.5, 0.0, 200.0), ORIZYX(0.0, 180.0, 0.0));
    FOR k := 1 TO n BY 2 DO
        IF k MOD 3 = 0 AND NOT done THEN
            acc := acc + k / 2.0;
        ELSE
            acc := acc - 1;
        ENDIF;
        MOVE LIN above WITH SPEED := 250.0, C_CP := 5.0;
        MOVE LIN below;
        magnet := TRUE;
        WAIT 0.2 SEC;
        MOVE LIN above;
    ENDFOR;
    CASE n OF
        1, 2: m := 0;
        3..5: m := n * 2;
    ELSE
        m := -1;
    ENDCASE;
    WHILE m > 0 DO
        m := m - 1;
        WRITELN(\"station {i}: \", m);
    ENDWHILE;
    REPEAT
        m := m + 1;
    UNTIL m >= 3 OR failed;
    MOVE PTP home WITH SPEED_PTP := 50;
    MOVE CIRCLE via_{i}, target_{i} WITH SPEED := 100.0;
    WAIT FOR ready;
    {{ a comment line }}
    IF again = TRUE THEN
        GOTO done_{i};
    ENDIF;
done_{i}:
    acc := acc * 0.5;
ENDPROCEDURE
"
    )
}

/// A program of at least `lines` lines.
pub fn long_program(lines: usize) -> String {
    let mut src = String::from(
        "PROGRAM big;\nVAR\n    INPUT BOOL : ready AT 1, again AT 2;\n    OUTPUT BOOL : magnet AT 1;\n    BOOL : done, failed;\n    REAL : total;\n",
    );
    let mut count = src.lines().count();
    let mut i = 0;
    while count < lines {
        let r = routine(i);
        count += r.lines().count();
        src.push_str(&r);
        i += 1;
    }
    src.push_str("BEGIN\n    station_0(3, total);\nENDPROGRAM\n");
    src
}
