# Generated from ManipulationProgram.g4 by ANTLR 4.13.2
# encoding: utf-8
from antlr4 import *
from io import StringIO
import sys
if sys.version_info[1] > 5:
	from typing import TextIO
else:
	from typing.io import TextIO

def serializedATN():
    return [
        4,1,55,226,2,0,7,0,2,1,7,1,2,2,7,2,2,3,7,3,2,4,7,4,2,5,7,5,2,6,7,
        6,2,7,7,7,2,8,7,8,2,9,7,9,2,10,7,10,2,11,7,11,2,12,7,12,2,13,7,13,
        2,14,7,14,2,15,7,15,2,16,7,16,2,17,7,17,1,0,1,0,5,0,39,8,0,10,0,
        12,0,42,9,0,1,0,5,0,45,8,0,10,0,12,0,48,9,0,1,0,1,0,1,1,1,1,1,1,
        1,1,5,1,56,8,1,10,1,12,1,59,9,1,1,2,1,2,1,2,1,2,1,2,1,2,1,2,1,2,
        1,2,1,2,1,2,1,2,1,2,1,2,5,2,75,8,2,10,2,12,2,78,9,2,1,2,1,2,3,2,
        82,8,2,1,3,1,3,1,3,3,3,87,8,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3,3,
        3,97,8,3,1,3,1,3,3,3,101,8,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3,3,3,
        111,8,3,1,4,1,4,1,4,1,4,3,4,117,8,4,1,5,1,5,3,5,121,8,5,1,5,3,5,
        124,8,5,1,5,1,5,3,5,128,8,5,1,5,1,5,5,5,132,8,5,10,5,12,5,135,9,
        5,1,5,3,5,138,8,5,1,5,1,5,1,6,1,6,1,6,1,6,5,6,146,8,6,10,6,12,6,
        149,9,6,1,7,1,7,3,7,153,8,7,1,7,1,7,3,7,157,8,7,1,7,1,7,3,7,161,
        8,7,1,8,1,8,1,8,1,8,3,8,167,8,8,1,9,1,9,1,9,1,9,1,9,1,10,1,10,1,
        10,1,10,1,10,1,11,1,11,1,11,1,11,1,11,1,11,1,11,1,11,1,11,1,11,1,
        11,3,11,190,8,11,3,11,192,8,11,1,12,1,12,1,12,1,12,1,13,1,13,1,13,
        1,13,1,14,1,14,5,14,204,8,14,10,14,12,14,207,9,14,1,14,1,14,1,15,
        1,15,1,15,1,15,5,15,215,8,15,10,15,12,15,218,9,15,1,15,1,15,1,16,
        1,16,1,17,1,17,1,17,0,0,18,0,2,4,6,8,10,12,14,16,18,20,22,24,26,
        28,30,32,34,0,6,1,0,2,7,1,0,16,19,1,0,26,28,1,0,35,38,1,0,50,51,
        2,0,2,2,50,50,236,0,36,1,0,0,0,2,51,1,0,0,0,4,81,1,0,0,0,6,110,1,
        0,0,0,8,116,1,0,0,0,10,118,1,0,0,0,12,141,1,0,0,0,14,152,1,0,0,0,
        16,166,1,0,0,0,18,168,1,0,0,0,20,173,1,0,0,0,22,178,1,0,0,0,24,193,
        1,0,0,0,26,197,1,0,0,0,28,201,1,0,0,0,30,210,1,0,0,0,32,221,1,0,
        0,0,34,223,1,0,0,0,36,40,3,2,1,0,37,39,3,6,3,0,38,37,1,0,0,0,39,
        42,1,0,0,0,40,38,1,0,0,0,40,41,1,0,0,0,41,46,1,0,0,0,42,40,1,0,0,
        0,43,45,3,8,4,0,44,43,1,0,0,0,45,48,1,0,0,0,46,44,1,0,0,0,46,47,
        1,0,0,0,47,49,1,0,0,0,48,46,1,0,0,0,49,50,5,0,0,1,50,1,1,0,0,0,51,
        52,5,1,0,0,52,53,3,32,16,0,53,57,5,40,0,0,54,56,3,4,2,0,55,54,1,
        0,0,0,56,59,1,0,0,0,57,55,1,0,0,0,57,58,1,0,0,0,58,3,1,0,0,0,59,
        57,1,0,0,0,60,61,7,0,0,0,61,62,5,51,0,0,62,82,5,40,0,0,63,64,5,8,
        0,0,64,65,5,51,0,0,65,82,5,40,0,0,66,67,5,9,0,0,67,68,3,32,16,0,
        68,69,5,40,0,0,69,82,1,0,0,0,70,71,5,10,0,0,71,76,3,32,16,0,72,73,
        5,42,0,0,73,75,3,32,16,0,74,72,1,0,0,0,75,78,1,0,0,0,76,74,1,0,0,
        0,76,77,1,0,0,0,77,79,1,0,0,0,78,76,1,0,0,0,79,80,5,40,0,0,80,82,
        1,0,0,0,81,60,1,0,0,0,81,63,1,0,0,0,81,66,1,0,0,0,81,70,1,0,0,0,
        82,5,1,0,0,0,83,84,5,11,0,0,84,86,3,32,16,0,85,87,5,51,0,0,86,85,
        1,0,0,0,86,87,1,0,0,0,87,88,1,0,0,0,88,89,5,40,0,0,89,111,1,0,0,
        0,90,91,5,12,0,0,91,92,3,32,16,0,92,93,5,39,0,0,93,96,3,30,15,0,
        94,95,5,14,0,0,95,97,3,30,15,0,96,94,1,0,0,0,96,97,1,0,0,0,97,100,
        1,0,0,0,98,99,5,15,0,0,99,101,3,34,17,0,100,98,1,0,0,0,100,101,1,
        0,0,0,101,102,1,0,0,0,102,103,5,40,0,0,103,111,1,0,0,0,104,105,5,
        13,0,0,105,106,3,32,16,0,106,107,5,39,0,0,107,108,5,51,0,0,108,109,
        5,40,0,0,109,111,1,0,0,0,110,83,1,0,0,0,110,90,1,0,0,0,110,104,1,
        0,0,0,111,7,1,0,0,0,112,117,3,10,5,0,113,117,3,22,11,0,114,117,3,
        24,12,0,115,117,3,26,13,0,116,112,1,0,0,0,116,113,1,0,0,0,116,114,
        1,0,0,0,116,115,1,0,0,0,117,9,1,0,0,0,118,120,7,1,0,0,119,121,3,
        32,16,0,120,119,1,0,0,0,120,121,1,0,0,0,121,123,1,0,0,0,122,124,
        3,12,6,0,123,122,1,0,0,0,123,124,1,0,0,0,124,127,1,0,0,0,125,126,
        5,21,0,0,126,128,3,32,16,0,127,125,1,0,0,0,127,128,1,0,0,0,128,129,
        1,0,0,0,129,133,3,14,7,0,130,132,3,16,8,0,131,130,1,0,0,0,132,135,
        1,0,0,0,133,131,1,0,0,0,133,134,1,0,0,0,134,137,1,0,0,0,135,133,
        1,0,0,0,136,138,3,18,9,0,137,136,1,0,0,0,137,138,1,0,0,0,138,139,
        1,0,0,0,139,140,5,40,0,0,140,11,1,0,0,0,141,142,5,20,0,0,142,147,
        3,32,16,0,143,144,5,42,0,0,144,146,3,32,16,0,145,143,1,0,0,0,146,
        149,1,0,0,0,147,145,1,0,0,0,147,148,1,0,0,0,148,13,1,0,0,0,149,147,
        1,0,0,0,150,151,5,22,0,0,151,153,3,32,16,0,152,150,1,0,0,0,152,153,
        1,0,0,0,153,156,1,0,0,0,154,155,5,23,0,0,155,157,3,32,16,0,156,154,
        1,0,0,0,156,157,1,0,0,0,157,160,1,0,0,0,158,159,5,24,0,0,159,161,
        3,32,16,0,160,158,1,0,0,0,160,161,1,0,0,0,161,15,1,0,0,0,162,163,
        7,2,0,0,163,167,5,49,0,0,164,165,5,25,0,0,165,167,3,30,15,0,166,
        162,1,0,0,0,166,164,1,0,0,0,167,17,1,0,0,0,168,169,5,41,0,0,169,
        170,3,20,10,0,170,171,5,34,0,0,171,172,3,20,10,0,172,19,1,0,0,0,
        173,174,3,32,16,0,174,175,5,43,0,0,175,176,3,32,16,0,176,177,5,44,
        0,0,177,21,1,0,0,0,178,179,5,29,0,0,179,180,5,31,0,0,180,181,5,43,
        0,0,181,182,3,32,16,0,182,183,5,44,0,0,183,184,7,3,0,0,184,185,5,
        49,0,0,185,191,3,28,14,0,186,189,5,30,0,0,187,190,3,28,14,0,188,
        190,3,22,11,0,189,187,1,0,0,0,189,188,1,0,0,0,190,192,1,0,0,0,191,
        186,1,0,0,0,191,192,1,0,0,0,192,23,1,0,0,0,193,194,5,32,0,0,194,
        195,5,49,0,0,195,196,3,28,14,0,196,25,1,0,0,0,197,198,5,33,0,0,198,
        199,5,51,0,0,199,200,5,40,0,0,200,27,1,0,0,0,201,205,5,45,0,0,202,
        204,3,8,4,0,203,202,1,0,0,0,204,207,1,0,0,0,205,203,1,0,0,0,205,
        206,1,0,0,0,206,208,1,0,0,0,207,205,1,0,0,0,208,209,5,46,0,0,209,
        29,1,0,0,0,210,211,5,47,0,0,211,216,5,49,0,0,212,213,5,42,0,0,213,
        215,5,49,0,0,214,212,1,0,0,0,215,218,1,0,0,0,216,214,1,0,0,0,216,
        217,1,0,0,0,217,219,1,0,0,0,218,216,1,0,0,0,219,220,5,48,0,0,220,
        31,1,0,0,0,221,222,7,4,0,0,222,33,1,0,0,0,223,224,7,5,0,0,224,35,
        1,0,0,0,24,40,46,57,76,81,86,96,100,110,116,120,123,127,133,137,
        147,152,156,160,166,189,191,205,216
    ]

class ManipulationProgramParser ( Parser ):

    grammarFileName = "ManipulationProgram.g4"

    atn = ATNDeserializer().deserialize(serializedATN())

    decisionsToDFA = [ DFA(ds, i) for i, ds in enumerate(atn.decisionToState) ]

    sharedContextCache = PredictionContextCache()

    literalNames = [ "<INVALID>", "'program'", "'assembly'", "'relgraph'", 
                     "'mpset'", "'beliefs'", "'paths'", "'scene'", "'robot'", 
                     "'target'", "'units'", "'tool'", "'pose'", "'path'", 
                     "'quat'", "'in'", "'twist'", "'pull'", "'put'", "'move'", 
                     "'carrying'", "'with'", "'from'", "'to'", "'via'", 
                     "'along'", "'force'", "'torque'", "'rotate'", "'if'", 
                     "'else'", "'belief'", "'retry'", "'abort'", "'->'", 
                     "'>='", "'<='", "'>'", "'<'", "'='", "';'", "':'", 
                     "','", "'('", "')'", "'{'", "'}'", "'['", "']'" ]

    symbolicNames = [ "<INVALID>", "PROGRAM", "ASSEMBLY", "RELGRAPH", "MPSET", 
                      "BELIEFS", "PATHS", "SCENE", "ROBOT", "TARGET", "UNITS", 
                      "TOOL", "POSE", "PATH", "QUAT", "IN", "TWIST", "PULL", 
                      "PUT", "MOVE", "CARRYING", "WITH", "FROM", "TO", "VIA", 
                      "ALONG", "FORCE", "TORQUE", "ROTATE", "IF", "ELSE", 
                      "BELIEF", "RETRY", "ABORT", "ARROW", "GE", "LE", "GT", 
                      "LT", "ASSIGN", "SEMI", "COLON", "COMMA", "LPAREN", 
                      "RPAREN", "LBRACE", "RBRACE", "LBRACK", "RBRACK", 
                      "NUMBER", "ID", "STRING", "LINE_COMMENT", "BLOCK_COMMENT", 
                      "WS", "ERRCHAR" ]

    RULE_program = 0
    RULE_header = 1
    RULE_headerItem = 2
    RULE_declaration = 3
    RULE_statement = 4
    RULE_primitive = 5
    RULE_carrying = 6
    RULE_motion = 7
    RULE_param = 8
    RULE_transition = 9
    RULE_sdofTerm = 10
    RULE_guard = 11
    RULE_retry = 12
    RULE_abort = 13
    RULE_block = 14
    RULE_vector = 15
    RULE_name = 16
    RULE_frame = 17

    ruleNames =  [ "program", "header", "headerItem", "declaration", "statement", 
                   "primitive", "carrying", "motion", "param", "transition", 
                   "sdofTerm", "guard", "retry", "abort", "block", "vector", 
                   "name", "frame" ]

    EOF = Token.EOF
    PROGRAM=1
    ASSEMBLY=2
    RELGRAPH=3
    MPSET=4
    BELIEFS=5
    PATHS=6
    SCENE=7
    ROBOT=8
    TARGET=9
    UNITS=10
    TOOL=11
    POSE=12
    PATH=13
    QUAT=14
    IN=15
    TWIST=16
    PULL=17
    PUT=18
    MOVE=19
    CARRYING=20
    WITH=21
    FROM=22
    TO=23
    VIA=24
    ALONG=25
    FORCE=26
    TORQUE=27
    ROTATE=28
    IF=29
    ELSE=30
    BELIEF=31
    RETRY=32
    ABORT=33
    ARROW=34
    GE=35
    LE=36
    GT=37
    LT=38
    ASSIGN=39
    SEMI=40
    COLON=41
    COMMA=42
    LPAREN=43
    RPAREN=44
    LBRACE=45
    RBRACE=46
    LBRACK=47
    RBRACK=48
    NUMBER=49
    ID=50
    STRING=51
    LINE_COMMENT=52
    BLOCK_COMMENT=53
    WS=54
    ERRCHAR=55

    def __init__(self, input:TokenStream, output:TextIO = sys.stdout):
        super().__init__(input, output)
        self.checkVersion("4.13.2")
        self._interp = ParserATNSimulator(self, self.atn, self.decisionsToDFA, self.sharedContextCache)
        self._predicates = None




    class ProgramContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def header(self):
            return self.getTypedRuleContext(ManipulationProgramParser.HeaderContext,0)


        def EOF(self):
            return self.getToken(ManipulationProgramParser.EOF, 0)

        def declaration(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.DeclarationContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.DeclarationContext,i)


        def statement(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.StatementContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.StatementContext,i)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_program

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitProgram" ):
                return visitor.visitProgram(self)
            else:
                return visitor.visitChildren(self)




    def program(self):

        localctx = ManipulationProgramParser.ProgramContext(self, self._ctx, self.state)
        self.enterRule(localctx, 0, self.RULE_program)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 36
            self.header()
            self.state = 40
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while (((_la) & ~0x3f) == 0 and ((1 << _la) & 14336) != 0):
                self.state = 37
                self.declaration()
                self.state = 42
                self._errHandler.sync(self)
                _la = self._input.LA(1)

            self.state = 46
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while (((_la) & ~0x3f) == 0 and ((1 << _la) & 13422755840) != 0):
                self.state = 43
                self.statement()
                self.state = 48
                self._errHandler.sync(self)
                _la = self._input.LA(1)

            self.state = 49
            self.match(ManipulationProgramParser.EOF)
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class HeaderContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def PROGRAM(self):
            return self.getToken(ManipulationProgramParser.PROGRAM, 0)

        def name(self):
            return self.getTypedRuleContext(ManipulationProgramParser.NameContext,0)


        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)

        def headerItem(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.HeaderItemContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.HeaderItemContext,i)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_header

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitHeader" ):
                return visitor.visitHeader(self)
            else:
                return visitor.visitChildren(self)




    def header(self):

        localctx = ManipulationProgramParser.HeaderContext(self, self._ctx, self.state)
        self.enterRule(localctx, 2, self.RULE_header)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 51
            self.match(ManipulationProgramParser.PROGRAM)
            self.state = 52
            self.name()
            self.state = 53
            self.match(ManipulationProgramParser.SEMI)
            self.state = 57
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while (((_la) & ~0x3f) == 0 and ((1 << _la) & 2044) != 0):
                self.state = 54
                self.headerItem()
                self.state = 59
                self._errHandler.sync(self)
                _la = self._input.LA(1)

        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class HeaderItemContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_headerItem

     
        def copyFrom(self, ctx:ParserRuleContext):
            super().copyFrom(ctx)



    class RobotItemContext(HeaderItemContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.HeaderItemContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def ROBOT(self):
            return self.getToken(ManipulationProgramParser.ROBOT, 0)
        def STRING(self):
            return self.getToken(ManipulationProgramParser.STRING, 0)
        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitRobotItem" ):
                return visitor.visitRobotItem(self)
            else:
                return visitor.visitChildren(self)


    class TargetItemContext(HeaderItemContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.HeaderItemContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def TARGET(self):
            return self.getToken(ManipulationProgramParser.TARGET, 0)
        def name(self):
            return self.getTypedRuleContext(ManipulationProgramParser.NameContext,0)

        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitTargetItem" ):
                return visitor.visitTargetItem(self)
            else:
                return visitor.visitChildren(self)


    class FileItemContext(HeaderItemContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.HeaderItemContext
            super().__init__(parser)
            self.key = None # Token
            self.copyFrom(ctx)

        def STRING(self):
            return self.getToken(ManipulationProgramParser.STRING, 0)
        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)
        def ASSEMBLY(self):
            return self.getToken(ManipulationProgramParser.ASSEMBLY, 0)
        def RELGRAPH(self):
            return self.getToken(ManipulationProgramParser.RELGRAPH, 0)
        def MPSET(self):
            return self.getToken(ManipulationProgramParser.MPSET, 0)
        def BELIEFS(self):
            return self.getToken(ManipulationProgramParser.BELIEFS, 0)
        def PATHS(self):
            return self.getToken(ManipulationProgramParser.PATHS, 0)
        def SCENE(self):
            return self.getToken(ManipulationProgramParser.SCENE, 0)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitFileItem" ):
                return visitor.visitFileItem(self)
            else:
                return visitor.visitChildren(self)


    class UnitsItemContext(HeaderItemContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.HeaderItemContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def UNITS(self):
            return self.getToken(ManipulationProgramParser.UNITS, 0)
        def name(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.NameContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.NameContext,i)

        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)
        def COMMA(self, i:int=None):
            if i is None:
                return self.getTokens(ManipulationProgramParser.COMMA)
            else:
                return self.getToken(ManipulationProgramParser.COMMA, i)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitUnitsItem" ):
                return visitor.visitUnitsItem(self)
            else:
                return visitor.visitChildren(self)



    def headerItem(self):

        localctx = ManipulationProgramParser.HeaderItemContext(self, self._ctx, self.state)
        self.enterRule(localctx, 4, self.RULE_headerItem)
        self._la = 0 # Token type
        try:
            self.state = 81
            self._errHandler.sync(self)
            token = self._input.LA(1)
            if token in [2, 3, 4, 5, 6, 7]:
                localctx = ManipulationProgramParser.FileItemContext(self, localctx)
                self.enterOuterAlt(localctx, 1)
                self.state = 60
                localctx.key = self._input.LT(1)
                _la = self._input.LA(1)
                if not((((_la) & ~0x3f) == 0 and ((1 << _la) & 252) != 0)):
                    localctx.key = self._errHandler.recoverInline(self)
                else:
                    self._errHandler.reportMatch(self)
                    self.consume()
                self.state = 61
                self.match(ManipulationProgramParser.STRING)
                self.state = 62
                self.match(ManipulationProgramParser.SEMI)
                pass
            elif token in [8]:
                localctx = ManipulationProgramParser.RobotItemContext(self, localctx)
                self.enterOuterAlt(localctx, 2)
                self.state = 63
                self.match(ManipulationProgramParser.ROBOT)
                self.state = 64
                self.match(ManipulationProgramParser.STRING)
                self.state = 65
                self.match(ManipulationProgramParser.SEMI)
                pass
            elif token in [9]:
                localctx = ManipulationProgramParser.TargetItemContext(self, localctx)
                self.enterOuterAlt(localctx, 3)
                self.state = 66
                self.match(ManipulationProgramParser.TARGET)
                self.state = 67
                self.name()
                self.state = 68
                self.match(ManipulationProgramParser.SEMI)
                pass
            elif token in [10]:
                localctx = ManipulationProgramParser.UnitsItemContext(self, localctx)
                self.enterOuterAlt(localctx, 4)
                self.state = 70
                self.match(ManipulationProgramParser.UNITS)
                self.state = 71
                self.name()
                self.state = 76
                self._errHandler.sync(self)
                _la = self._input.LA(1)
                while _la==42:
                    self.state = 72
                    self.match(ManipulationProgramParser.COMMA)
                    self.state = 73
                    self.name()
                    self.state = 78
                    self._errHandler.sync(self)
                    _la = self._input.LA(1)

                self.state = 79
                self.match(ManipulationProgramParser.SEMI)
                pass
            else:
                raise NoViableAltException(self)

        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class DeclarationContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_declaration

     
        def copyFrom(self, ctx:ParserRuleContext):
            super().copyFrom(ctx)



    class PathDeclContext(DeclarationContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.DeclarationContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def PATH(self):
            return self.getToken(ManipulationProgramParser.PATH, 0)
        def name(self):
            return self.getTypedRuleContext(ManipulationProgramParser.NameContext,0)

        def ASSIGN(self):
            return self.getToken(ManipulationProgramParser.ASSIGN, 0)
        def STRING(self):
            return self.getToken(ManipulationProgramParser.STRING, 0)
        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitPathDecl" ):
                return visitor.visitPathDecl(self)
            else:
                return visitor.visitChildren(self)


    class ToolDeclContext(DeclarationContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.DeclarationContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def TOOL(self):
            return self.getToken(ManipulationProgramParser.TOOL, 0)
        def name(self):
            return self.getTypedRuleContext(ManipulationProgramParser.NameContext,0)

        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)
        def STRING(self):
            return self.getToken(ManipulationProgramParser.STRING, 0)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitToolDecl" ):
                return visitor.visitToolDecl(self)
            else:
                return visitor.visitChildren(self)


    class PoseDeclContext(DeclarationContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.DeclarationContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def POSE(self):
            return self.getToken(ManipulationProgramParser.POSE, 0)
        def name(self):
            return self.getTypedRuleContext(ManipulationProgramParser.NameContext,0)

        def ASSIGN(self):
            return self.getToken(ManipulationProgramParser.ASSIGN, 0)
        def vector(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.VectorContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.VectorContext,i)

        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)
        def QUAT(self):
            return self.getToken(ManipulationProgramParser.QUAT, 0)
        def IN(self):
            return self.getToken(ManipulationProgramParser.IN, 0)
        def frame(self):
            return self.getTypedRuleContext(ManipulationProgramParser.FrameContext,0)


        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitPoseDecl" ):
                return visitor.visitPoseDecl(self)
            else:
                return visitor.visitChildren(self)



    def declaration(self):

        localctx = ManipulationProgramParser.DeclarationContext(self, self._ctx, self.state)
        self.enterRule(localctx, 6, self.RULE_declaration)
        self._la = 0 # Token type
        try:
            self.state = 110
            self._errHandler.sync(self)
            token = self._input.LA(1)
            if token in [11]:
                localctx = ManipulationProgramParser.ToolDeclContext(self, localctx)
                self.enterOuterAlt(localctx, 1)
                self.state = 83
                self.match(ManipulationProgramParser.TOOL)
                self.state = 84
                self.name()
                self.state = 86
                self._errHandler.sync(self)
                _la = self._input.LA(1)
                if _la==51:
                    self.state = 85
                    self.match(ManipulationProgramParser.STRING)


                self.state = 88
                self.match(ManipulationProgramParser.SEMI)
                pass
            elif token in [12]:
                localctx = ManipulationProgramParser.PoseDeclContext(self, localctx)
                self.enterOuterAlt(localctx, 2)
                self.state = 90
                self.match(ManipulationProgramParser.POSE)
                self.state = 91
                self.name()
                self.state = 92
                self.match(ManipulationProgramParser.ASSIGN)
                self.state = 93
                self.vector()
                self.state = 96
                self._errHandler.sync(self)
                _la = self._input.LA(1)
                if _la==14:
                    self.state = 94
                    self.match(ManipulationProgramParser.QUAT)
                    self.state = 95
                    self.vector()


                self.state = 100
                self._errHandler.sync(self)
                _la = self._input.LA(1)
                if _la==15:
                    self.state = 98
                    self.match(ManipulationProgramParser.IN)
                    self.state = 99
                    self.frame()


                self.state = 102
                self.match(ManipulationProgramParser.SEMI)
                pass
            elif token in [13]:
                localctx = ManipulationProgramParser.PathDeclContext(self, localctx)
                self.enterOuterAlt(localctx, 3)
                self.state = 104
                self.match(ManipulationProgramParser.PATH)
                self.state = 105
                self.name()
                self.state = 106
                self.match(ManipulationProgramParser.ASSIGN)
                self.state = 107
                self.match(ManipulationProgramParser.STRING)
                self.state = 108
                self.match(ManipulationProgramParser.SEMI)
                pass
            else:
                raise NoViableAltException(self)

        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class StatementContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def primitive(self):
            return self.getTypedRuleContext(ManipulationProgramParser.PrimitiveContext,0)


        def guard(self):
            return self.getTypedRuleContext(ManipulationProgramParser.GuardContext,0)


        def retry(self):
            return self.getTypedRuleContext(ManipulationProgramParser.RetryContext,0)


        def abort(self):
            return self.getTypedRuleContext(ManipulationProgramParser.AbortContext,0)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_statement

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitStatement" ):
                return visitor.visitStatement(self)
            else:
                return visitor.visitChildren(self)




    def statement(self):

        localctx = ManipulationProgramParser.StatementContext(self, self._ctx, self.state)
        self.enterRule(localctx, 8, self.RULE_statement)
        try:
            self.state = 116
            self._errHandler.sync(self)
            token = self._input.LA(1)
            if token in [16, 17, 18, 19]:
                self.enterOuterAlt(localctx, 1)
                self.state = 112
                self.primitive()
                pass
            elif token in [29]:
                self.enterOuterAlt(localctx, 2)
                self.state = 113
                self.guard()
                pass
            elif token in [32]:
                self.enterOuterAlt(localctx, 3)
                self.state = 114
                self.retry()
                pass
            elif token in [33]:
                self.enterOuterAlt(localctx, 4)
                self.state = 115
                self.abort()
                pass
            else:
                raise NoViableAltException(self)

        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class PrimitiveContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser
            self.op = None # Token

        def motion(self):
            return self.getTypedRuleContext(ManipulationProgramParser.MotionContext,0)


        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)

        def TWIST(self):
            return self.getToken(ManipulationProgramParser.TWIST, 0)

        def PULL(self):
            return self.getToken(ManipulationProgramParser.PULL, 0)

        def PUT(self):
            return self.getToken(ManipulationProgramParser.PUT, 0)

        def MOVE(self):
            return self.getToken(ManipulationProgramParser.MOVE, 0)

        def name(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.NameContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.NameContext,i)


        def carrying(self):
            return self.getTypedRuleContext(ManipulationProgramParser.CarryingContext,0)


        def WITH(self):
            return self.getToken(ManipulationProgramParser.WITH, 0)

        def param(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.ParamContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.ParamContext,i)


        def transition(self):
            return self.getTypedRuleContext(ManipulationProgramParser.TransitionContext,0)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_primitive

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitPrimitive" ):
                return visitor.visitPrimitive(self)
            else:
                return visitor.visitChildren(self)




    def primitive(self):

        localctx = ManipulationProgramParser.PrimitiveContext(self, self._ctx, self.state)
        self.enterRule(localctx, 10, self.RULE_primitive)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 118
            localctx.op = self._input.LT(1)
            _la = self._input.LA(1)
            if not((((_la) & ~0x3f) == 0 and ((1 << _la) & 983040) != 0)):
                localctx.op = self._errHandler.recoverInline(self)
            else:
                self._errHandler.reportMatch(self)
                self.consume()
            self.state = 120
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==50 or _la==51:
                self.state = 119
                self.name()


            self.state = 123
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==20:
                self.state = 122
                self.carrying()


            self.state = 127
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==21:
                self.state = 125
                self.match(ManipulationProgramParser.WITH)
                self.state = 126
                self.name()


            self.state = 129
            self.motion()
            self.state = 133
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while (((_la) & ~0x3f) == 0 and ((1 << _la) & 503316480) != 0):
                self.state = 130
                self.param()
                self.state = 135
                self._errHandler.sync(self)
                _la = self._input.LA(1)

            self.state = 137
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==41:
                self.state = 136
                self.transition()


            self.state = 139
            self.match(ManipulationProgramParser.SEMI)
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class CarryingContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def CARRYING(self):
            return self.getToken(ManipulationProgramParser.CARRYING, 0)

        def name(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.NameContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.NameContext,i)


        def COMMA(self, i:int=None):
            if i is None:
                return self.getTokens(ManipulationProgramParser.COMMA)
            else:
                return self.getToken(ManipulationProgramParser.COMMA, i)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_carrying

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitCarrying" ):
                return visitor.visitCarrying(self)
            else:
                return visitor.visitChildren(self)




    def carrying(self):

        localctx = ManipulationProgramParser.CarryingContext(self, self._ctx, self.state)
        self.enterRule(localctx, 12, self.RULE_carrying)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 141
            self.match(ManipulationProgramParser.CARRYING)
            self.state = 142
            self.name()
            self.state = 147
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while _la==42:
                self.state = 143
                self.match(ManipulationProgramParser.COMMA)
                self.state = 144
                self.name()
                self.state = 149
                self._errHandler.sync(self)
                _la = self._input.LA(1)

        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class MotionContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def FROM(self):
            return self.getToken(ManipulationProgramParser.FROM, 0)

        def name(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.NameContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.NameContext,i)


        def TO(self):
            return self.getToken(ManipulationProgramParser.TO, 0)

        def VIA(self):
            return self.getToken(ManipulationProgramParser.VIA, 0)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_motion

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitMotion" ):
                return visitor.visitMotion(self)
            else:
                return visitor.visitChildren(self)




    def motion(self):

        localctx = ManipulationProgramParser.MotionContext(self, self._ctx, self.state)
        self.enterRule(localctx, 14, self.RULE_motion)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 152
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==22:
                self.state = 150
                self.match(ManipulationProgramParser.FROM)
                self.state = 151
                self.name()


            self.state = 156
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==23:
                self.state = 154
                self.match(ManipulationProgramParser.TO)
                self.state = 155
                self.name()


            self.state = 160
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==24:
                self.state = 158
                self.match(ManipulationProgramParser.VIA)
                self.state = 159
                self.name()


        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class ParamContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_param

     
        def copyFrom(self, ctx:ParserRuleContext):
            super().copyFrom(ctx)



    class AlongParamContext(ParamContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.ParamContext
            super().__init__(parser)
            self.copyFrom(ctx)

        def ALONG(self):
            return self.getToken(ManipulationProgramParser.ALONG, 0)
        def vector(self):
            return self.getTypedRuleContext(ManipulationProgramParser.VectorContext,0)


        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitAlongParam" ):
                return visitor.visitAlongParam(self)
            else:
                return visitor.visitChildren(self)


    class ScalarParamContext(ParamContext):

        def __init__(self, parser, ctx:ParserRuleContext): # actually a ManipulationProgramParser.ParamContext
            super().__init__(parser)
            self.kind = None # Token
            self.copyFrom(ctx)

        def NUMBER(self):
            return self.getToken(ManipulationProgramParser.NUMBER, 0)
        def FORCE(self):
            return self.getToken(ManipulationProgramParser.FORCE, 0)
        def TORQUE(self):
            return self.getToken(ManipulationProgramParser.TORQUE, 0)
        def ROTATE(self):
            return self.getToken(ManipulationProgramParser.ROTATE, 0)

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitScalarParam" ):
                return visitor.visitScalarParam(self)
            else:
                return visitor.visitChildren(self)



    def param(self):

        localctx = ManipulationProgramParser.ParamContext(self, self._ctx, self.state)
        self.enterRule(localctx, 16, self.RULE_param)
        self._la = 0 # Token type
        try:
            self.state = 166
            self._errHandler.sync(self)
            token = self._input.LA(1)
            if token in [26, 27, 28]:
                localctx = ManipulationProgramParser.ScalarParamContext(self, localctx)
                self.enterOuterAlt(localctx, 1)
                self.state = 162
                localctx.kind = self._input.LT(1)
                _la = self._input.LA(1)
                if not((((_la) & ~0x3f) == 0 and ((1 << _la) & 469762048) != 0)):
                    localctx.kind = self._errHandler.recoverInline(self)
                else:
                    self._errHandler.reportMatch(self)
                    self.consume()
                self.state = 163
                self.match(ManipulationProgramParser.NUMBER)
                pass
            elif token in [25]:
                localctx = ManipulationProgramParser.AlongParamContext(self, localctx)
                self.enterOuterAlt(localctx, 2)
                self.state = 164
                self.match(ManipulationProgramParser.ALONG)
                self.state = 165
                self.vector()
                pass
            else:
                raise NoViableAltException(self)

        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class TransitionContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def COLON(self):
            return self.getToken(ManipulationProgramParser.COLON, 0)

        def sdofTerm(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.SdofTermContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.SdofTermContext,i)


        def ARROW(self):
            return self.getToken(ManipulationProgramParser.ARROW, 0)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_transition

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitTransition" ):
                return visitor.visitTransition(self)
            else:
                return visitor.visitChildren(self)




    def transition(self):

        localctx = ManipulationProgramParser.TransitionContext(self, self._ctx, self.state)
        self.enterRule(localctx, 18, self.RULE_transition)
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 168
            self.match(ManipulationProgramParser.COLON)
            self.state = 169
            self.sdofTerm()
            self.state = 170
            self.match(ManipulationProgramParser.ARROW)
            self.state = 171
            self.sdofTerm()
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class SdofTermContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def name(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.NameContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.NameContext,i)


        def LPAREN(self):
            return self.getToken(ManipulationProgramParser.LPAREN, 0)

        def RPAREN(self):
            return self.getToken(ManipulationProgramParser.RPAREN, 0)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_sdofTerm

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitSdofTerm" ):
                return visitor.visitSdofTerm(self)
            else:
                return visitor.visitChildren(self)




    def sdofTerm(self):

        localctx = ManipulationProgramParser.SdofTermContext(self, self._ctx, self.state)
        self.enterRule(localctx, 20, self.RULE_sdofTerm)
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 173
            self.name()
            self.state = 174
            self.match(ManipulationProgramParser.LPAREN)
            self.state = 175
            self.name()
            self.state = 176
            self.match(ManipulationProgramParser.RPAREN)
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class GuardContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser
            self.cmp = None # Token

        def IF(self):
            return self.getToken(ManipulationProgramParser.IF, 0)

        def BELIEF(self):
            return self.getToken(ManipulationProgramParser.BELIEF, 0)

        def LPAREN(self):
            return self.getToken(ManipulationProgramParser.LPAREN, 0)

        def name(self):
            return self.getTypedRuleContext(ManipulationProgramParser.NameContext,0)


        def RPAREN(self):
            return self.getToken(ManipulationProgramParser.RPAREN, 0)

        def NUMBER(self):
            return self.getToken(ManipulationProgramParser.NUMBER, 0)

        def block(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.BlockContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.BlockContext,i)


        def GE(self):
            return self.getToken(ManipulationProgramParser.GE, 0)

        def GT(self):
            return self.getToken(ManipulationProgramParser.GT, 0)

        def LE(self):
            return self.getToken(ManipulationProgramParser.LE, 0)

        def LT(self):
            return self.getToken(ManipulationProgramParser.LT, 0)

        def ELSE(self):
            return self.getToken(ManipulationProgramParser.ELSE, 0)

        def guard(self):
            return self.getTypedRuleContext(ManipulationProgramParser.GuardContext,0)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_guard

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitGuard" ):
                return visitor.visitGuard(self)
            else:
                return visitor.visitChildren(self)




    def guard(self):

        localctx = ManipulationProgramParser.GuardContext(self, self._ctx, self.state)
        self.enterRule(localctx, 22, self.RULE_guard)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 178
            self.match(ManipulationProgramParser.IF)
            self.state = 179
            self.match(ManipulationProgramParser.BELIEF)
            self.state = 180
            self.match(ManipulationProgramParser.LPAREN)
            self.state = 181
            self.name()
            self.state = 182
            self.match(ManipulationProgramParser.RPAREN)
            self.state = 183
            localctx.cmp = self._input.LT(1)
            _la = self._input.LA(1)
            if not((((_la) & ~0x3f) == 0 and ((1 << _la) & 515396075520) != 0)):
                localctx.cmp = self._errHandler.recoverInline(self)
            else:
                self._errHandler.reportMatch(self)
                self.consume()
            self.state = 184
            self.match(ManipulationProgramParser.NUMBER)
            self.state = 185
            self.block()
            self.state = 191
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            if _la==30:
                self.state = 186
                self.match(ManipulationProgramParser.ELSE)
                self.state = 189
                self._errHandler.sync(self)
                token = self._input.LA(1)
                if token in [45]:
                    self.state = 187
                    self.block()
                    pass
                elif token in [29]:
                    self.state = 188
                    self.guard()
                    pass
                else:
                    raise NoViableAltException(self)



        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class RetryContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def RETRY(self):
            return self.getToken(ManipulationProgramParser.RETRY, 0)

        def NUMBER(self):
            return self.getToken(ManipulationProgramParser.NUMBER, 0)

        def block(self):
            return self.getTypedRuleContext(ManipulationProgramParser.BlockContext,0)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_retry

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitRetry" ):
                return visitor.visitRetry(self)
            else:
                return visitor.visitChildren(self)




    def retry(self):

        localctx = ManipulationProgramParser.RetryContext(self, self._ctx, self.state)
        self.enterRule(localctx, 24, self.RULE_retry)
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 193
            self.match(ManipulationProgramParser.RETRY)
            self.state = 194
            self.match(ManipulationProgramParser.NUMBER)
            self.state = 195
            self.block()
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class AbortContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def ABORT(self):
            return self.getToken(ManipulationProgramParser.ABORT, 0)

        def STRING(self):
            return self.getToken(ManipulationProgramParser.STRING, 0)

        def SEMI(self):
            return self.getToken(ManipulationProgramParser.SEMI, 0)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_abort

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitAbort" ):
                return visitor.visitAbort(self)
            else:
                return visitor.visitChildren(self)




    def abort(self):

        localctx = ManipulationProgramParser.AbortContext(self, self._ctx, self.state)
        self.enterRule(localctx, 26, self.RULE_abort)
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 197
            self.match(ManipulationProgramParser.ABORT)
            self.state = 198
            self.match(ManipulationProgramParser.STRING)
            self.state = 199
            self.match(ManipulationProgramParser.SEMI)
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class BlockContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def LBRACE(self):
            return self.getToken(ManipulationProgramParser.LBRACE, 0)

        def RBRACE(self):
            return self.getToken(ManipulationProgramParser.RBRACE, 0)

        def statement(self, i:int=None):
            if i is None:
                return self.getTypedRuleContexts(ManipulationProgramParser.StatementContext)
            else:
                return self.getTypedRuleContext(ManipulationProgramParser.StatementContext,i)


        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_block

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitBlock" ):
                return visitor.visitBlock(self)
            else:
                return visitor.visitChildren(self)




    def block(self):

        localctx = ManipulationProgramParser.BlockContext(self, self._ctx, self.state)
        self.enterRule(localctx, 28, self.RULE_block)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 201
            self.match(ManipulationProgramParser.LBRACE)
            self.state = 205
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while (((_la) & ~0x3f) == 0 and ((1 << _la) & 13422755840) != 0):
                self.state = 202
                self.statement()
                self.state = 207
                self._errHandler.sync(self)
                _la = self._input.LA(1)

            self.state = 208
            self.match(ManipulationProgramParser.RBRACE)
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class VectorContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def LBRACK(self):
            return self.getToken(ManipulationProgramParser.LBRACK, 0)

        def NUMBER(self, i:int=None):
            if i is None:
                return self.getTokens(ManipulationProgramParser.NUMBER)
            else:
                return self.getToken(ManipulationProgramParser.NUMBER, i)

        def RBRACK(self):
            return self.getToken(ManipulationProgramParser.RBRACK, 0)

        def COMMA(self, i:int=None):
            if i is None:
                return self.getTokens(ManipulationProgramParser.COMMA)
            else:
                return self.getToken(ManipulationProgramParser.COMMA, i)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_vector

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitVector" ):
                return visitor.visitVector(self)
            else:
                return visitor.visitChildren(self)




    def vector(self):

        localctx = ManipulationProgramParser.VectorContext(self, self._ctx, self.state)
        self.enterRule(localctx, 30, self.RULE_vector)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 210
            self.match(ManipulationProgramParser.LBRACK)
            self.state = 211
            self.match(ManipulationProgramParser.NUMBER)
            self.state = 216
            self._errHandler.sync(self)
            _la = self._input.LA(1)
            while _la==42:
                self.state = 212
                self.match(ManipulationProgramParser.COMMA)
                self.state = 213
                self.match(ManipulationProgramParser.NUMBER)
                self.state = 218
                self._errHandler.sync(self)
                _la = self._input.LA(1)

            self.state = 219
            self.match(ManipulationProgramParser.RBRACK)
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class NameContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def ID(self):
            return self.getToken(ManipulationProgramParser.ID, 0)

        def STRING(self):
            return self.getToken(ManipulationProgramParser.STRING, 0)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_name

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitName" ):
                return visitor.visitName(self)
            else:
                return visitor.visitChildren(self)




    def name(self):

        localctx = ManipulationProgramParser.NameContext(self, self._ctx, self.state)
        self.enterRule(localctx, 32, self.RULE_name)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 221
            _la = self._input.LA(1)
            if not(_la==50 or _la==51):
                self._errHandler.recoverInline(self)
            else:
                self._errHandler.reportMatch(self)
                self.consume()
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx


    class FrameContext(ParserRuleContext):
        __slots__ = 'parser'

        def __init__(self, parser, parent:ParserRuleContext=None, invokingState:int=-1):
            super().__init__(parent, invokingState)
            self.parser = parser

        def ASSEMBLY(self):
            return self.getToken(ManipulationProgramParser.ASSEMBLY, 0)

        def ID(self):
            return self.getToken(ManipulationProgramParser.ID, 0)

        def getRuleIndex(self):
            return ManipulationProgramParser.RULE_frame

        def accept(self, visitor:ParseTreeVisitor):
            if hasattr( visitor, "visitFrame" ):
                return visitor.visitFrame(self)
            else:
                return visitor.visitChildren(self)




    def frame(self):

        localctx = ManipulationProgramParser.FrameContext(self, self._ctx, self.state)
        self.enterRule(localctx, 34, self.RULE_frame)
        self._la = 0 # Token type
        try:
            self.enterOuterAlt(localctx, 1)
            self.state = 223
            _la = self._input.LA(1)
            if not(_la==2 or _la==50):
                self._errHandler.recoverInline(self)
            else:
                self._errHandler.reportMatch(self)
                self.consume()
        except RecognitionException as re:
            localctx.exception = re
            self._errHandler.reportError(self, re)
            self._errHandler.recover(self, re)
        finally:
            self.exitRule()
        return localctx





