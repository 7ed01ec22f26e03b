/*
 * ManipulationProgram: the maintplan robot program language (paper Sec. IV).
 *
 * A program serialises a sequenced set of manipulation primitives {MP} as close to
 * the paper's formalism (Sec. III.A.1, rule (3)) as a readable text allows:
 *
 *     paper:    fits(screw_1) <= twist[sd.M4, rot(screw_1)]
 *     program:  twist screw_1 with sd.M4 from screw_1.approach to screw_1.target
 *                   along [0, 0, 1] torque 0.8 : rot(screw_1) -> fits(screw_1);
 *
 * Layout: a header (what the program was compiled from, as paths relative to the
 * program file; robot, target, units), declarations (tools, named poses, path
 * references into a maintplan.paths artifact), then one statement per primitive,
 * with the little logic the paper anticipates: a guard on a belief and a bounded retry.
 *
 * Regenerate the Python parser with `make grammar` (never edit generated/ by hand).
 */
grammar ManipulationProgram;

// ------------------------------------------------------------------ parser
program     : header declaration* statement* EOF ;

header      : PROGRAM name SEMI headerItem* ;

headerItem  : key=(ASSEMBLY | RELGRAPH | MPSET | BELIEFS | PATHS | SCENE) STRING SEMI   # fileItem
            | ROBOT STRING SEMI                                                     # robotItem
            | TARGET name SEMI                                                      # targetItem
            | UNITS name (COMMA name)* SEMI                                         # unitsItem
            ;

declaration : TOOL name STRING? SEMI                                   # toolDecl
            | POSE name ASSIGN vector (QUAT vector)? (IN frame)? SEMI  # poseDecl
            | PATH name ASSIGN STRING SEMI                             # pathDecl
            ;

statement   : primitive
            | guard
            | retry
            | abort
            ;

// twist | pull | put need a component, a tool, a motion and a transition; a plain
// `move` (a leg between primitives) needs only a motion. The checker says which is missing.
primitive   : op=(TWIST | PULL | PUT | MOVE) name? carrying? (WITH name)? motion param* transition? SEMI ;

carrying    : CARRYING name (COMMA name)* ;

motion      : (FROM name)? (TO name)? (VIA name)? ;

param       : kind=(FORCE | TORQUE | ROTATE) NUMBER    # scalarParam
            | ALONG vector                             # alongParam
            ;

// sdof_k(C) -> sdof_{k+1}(C), Eq. (2)-(3)
transition  : COLON sdofTerm ARROW sdofTerm ;

sdofTerm    : name LPAREN name RPAREN ;

guard       : IF BELIEF LPAREN name RPAREN cmp=(GE | GT | LE | LT) NUMBER block (ELSE (block | guard))? ;

retry       : RETRY NUMBER block ;

abort       : ABORT STRING SEMI ;

block       : LBRACE statement* RBRACE ;

vector      : LBRACK NUMBER (COMMA NUMBER)* RBRACK ;

name        : ID | STRING ;

// the reference frame F_R of a pose: the assembly frame or the world (robot base) frame
frame       : ASSEMBLY | ID ;

// ------------------------------------------------------------------ lexer
PROGRAM  : 'program' ;
ASSEMBLY : 'assembly' ;
RELGRAPH : 'relgraph' ;
MPSET    : 'mpset' ;
BELIEFS  : 'beliefs' ;
PATHS    : 'paths' ;
SCENE    : 'scene' ;
ROBOT    : 'robot' ;
TARGET   : 'target' ;
UNITS    : 'units' ;
TOOL     : 'tool' ;
POSE     : 'pose' ;
PATH     : 'path' ;
QUAT     : 'quat' ;
IN       : 'in' ;
TWIST    : 'twist' ;
PULL     : 'pull' ;
PUT      : 'put' ;
MOVE     : 'move' ;
CARRYING : 'carrying' ;
WITH     : 'with' ;
FROM     : 'from' ;
TO       : 'to' ;
VIA      : 'via' ;
ALONG    : 'along' ;
FORCE    : 'force' ;
TORQUE   : 'torque' ;
ROTATE   : 'rotate' ;
IF       : 'if' ;
ELSE     : 'else' ;
BELIEF   : 'belief' ;
RETRY    : 'retry' ;
ABORT    : 'abort' ;

ARROW  : '->' ;
GE     : '>=' ;
LE     : '<=' ;
GT     : '>' ;
LT     : '<' ;
ASSIGN : '=' ;
SEMI   : ';' ;
COLON  : ':' ;
COMMA  : ',' ;
LPAREN : '(' ;
RPAREN : ')' ;
LBRACE : '{' ;
RBRACE : '}' ;
LBRACK : '[' ;
RBRACK : ']' ;

NUMBER : '-'? ( DIGIT+ ('.' DIGIT*)? | '.' DIGIT+ ) ([eE] [+-]? DIGIT+)? ;

// Tool names like gr.2f or sd.M4 and component ids like screw_1 or hose-2 are plain
// identifiers; a dash must be followed by a letter or digit so that `a->b` stays an arrow.
ID     : [A-Za-z_] [A-Za-z0-9_]* ( [.-] [A-Za-z0-9_]+ )* ;

STRING : '"' ( ~["\\\r\n] | '\\' ["\\nt] )* '"' ;

LINE_COMMENT  : '//' ~[\r\n]* -> channel(HIDDEN) ;
BLOCK_COMMENT : '/*' .*? '*/' -> channel(HIDDEN) ;
WS            : [ \t\r\n\f]+ -> skip ;

// Anything else becomes a token the parser rejects, so the lexer itself never reports.
ERRCHAR : . ;

fragment DIGIT : [0-9] ;
